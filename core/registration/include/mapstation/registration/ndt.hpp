#pragma once
// The Normal Distributions Transform (Biber & Strasser 2003, Magnusson 2009): the target is cut
// into cubic cells, each summarised by the mean and covariance of its points (eq. 8-9 of the
// seed); a source point's residual is its offset from the mean of the cells around it, weighted by
// the inverse covariance (eq. 10). Flat cells get their small eigenvalues raised so Sigma^-1 stays
// bounded. Solved coarse to fine over several cell sizes by Gauss-Newton on SE(3) with a robust
// kernel on the Mahalanobis distance (it plays the part of Magnusson's Gaussian score).
#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "mapstation/geometry/se3.hpp"
#include "mapstation/registration/kdtree.hpp"
#include "mapstation/registration/registration_result.hpp"
#include "mapstation/registration/robust_kernel.hpp"

namespace mapstation::registration {

struct NdtOptions {
  // Cell edges (metres), coarse to fine: big cells see far, small cells are precise.
  std::vector<double> resolutions = {2.0, 1.0, 0.5};
  int max_iterations_per_level = 30;
  // registerClouds builds the cells from the target downsampled to this voxel (metres), finer than
  // the source's: a cell needs several points for its covariance (0 = every target point).
  double target_voxel_size = 0.1;
  // Cells with fewer target points have no reliable covariance and are left out.
  int min_points_per_cell = 5;
  // A level whose cells (those with min_points_per_cell) hold less than this share of the target
  // points is rebuilt with cells twice as large, until it does or it reaches the previous level's
  // size (then merged with it); 0 = keep the levels as given. On sparse keyframes (FAST-LIO2's
  // Livox scans, ~5000 points over 50 m) a 0.5 m cell rarely holds 5 points, so the finest level
  // finds almost no cells and the solve fails however good the guess.
  double min_cell_coverage = 0.5;
  // Covariance regularisation: eigenvalues below this share of the largest are raised to it
  // (Magnusson uses 0.001-0.01), so a planar cell has a finite Sigma^-1 across the plane.
  double eigenvalue_ratio = 0.01;
  // On the Mahalanobis distance |r| (dimensionless).
  RobustKernel kernel{RobustKernelType::Cauchy, 1.0};
  // Per step, at the finest level (metres, radians). Gauss-Newton on NDT converges fast near the
  // optimum, so 0.1 mm steps leave an error far below the cell statistics' own.
  double translation_tolerance = 1e-4;
  double rotation_tolerance = 1e-4;
  double coarse_tolerance_factor = 10.0;  // coarser levels stop at this many times the tolerances
  // Coarser levels run on an even subset of about this many source points; 0 = always all.
  std::size_t coarse_points = 1500;
  // Cells a point is compared with: 1 = the cell holding it (fast), 7 = also its six face
  // neighbours (a wider basin, seven times the lookups). The levels before the finest use
  // coarse_neighbour_cells, and there a point is compared with the nearest of them only (in
  // Mahalanobis distance): with one cell, a 1 m / 10 deg guess on a KITTI pair (points moved by up
  // to 4 m) ends 37-73 cm off from half the directions tried; with seven it converges (issue 20).
  int neighbour_cells = 1;
  int coarse_neighbour_cells = 7;
  std::size_t min_points = 10;
  double min_correspondence_ratio = 0.05;
  double min_thickness_ratio = 0.01;    // see IcpOptions
  double degeneracy_ratio = 1e-6;
  // Fitness (inliers, RMSE) is measured like ICP's: nearest target point within this distance.
  double inlier_distance = 0.5;
  int threads = 1;  // 0 = all cores

  std::string validate() const;
};

// The target's cells at every resolution of the options, plus a k-d tree for the fitness.
class NdtTarget {
 public:
  NdtTarget();
  NdtTarget(std::vector<Eigen::Vector3d> points, const NdtOptions& options);
  ~NdtTarget();
  NdtTarget(NdtTarget&&) noexcept;
  NdtTarget& operator=(NdtTarget&&) noexcept;

  const KdTree& tree() const { return tree_; }
  std::size_t levels() const;
  std::size_t cellCount(std::size_t level) const;
  // The cell edge of each level as built (options.resolutions after min_cell_coverage).
  std::vector<double> resolutions() const;

  struct Levels;  // private storage (src/ndt.cpp)
  const Levels& storage() const { return *levels_; }

 private:
  KdTree tree_;
  std::unique_ptr<Levels> levels_;
};

// `target` must have been built with the same resolutions, min_points_per_cell and
// eigenvalue_ratio (else InvalidOptions). information = sum J^T Sigma^-1 J (already in m^-2) at
// the solution of the finest level.
RegistrationResult alignNdt(const std::vector<Eigen::Vector3d>& source, const NdtTarget& target,
                            const geometry::Pose3& initial_guess, const NdtOptions& options);

}  // namespace mapstation::registration
