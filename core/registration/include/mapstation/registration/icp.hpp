#pragma once
// ICP between two clouds: point-to-point (eq. 7 of the seed) or point-to-plane, solved by
// Gauss-Newton on SE(3) with iteratively reweighted robust kernels and a coarse-to-fine schedule
// of maximum correspondence distances. Correspondences are re-found at every step (nearest target
// point in a k-d tree). The normal equations are summed over fixed chunks of the source in a
// fixed order, so 1 and N threads give the same result.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "mapstation/geometry/se3.hpp"
#include "mapstation/registration/kdtree.hpp"
#include "mapstation/registration/registration_result.hpp"
#include "mapstation/registration/robust_kernel.hpp"

namespace mapstation::registration {

enum class IcpVariant { PointToPoint, PointToPlane };

struct IcpOptions {
  IcpVariant variant = IcpVariant::PointToPlane;
  // Maximum correspondence distances (metres), coarse to fine. Each stage runs until the update is
  // below the tolerances; the last one is the final gate and defines inliers and fitness. A wide
  // first stage pulls in a far guess, the narrow last one keeps wrong matches out of the solution.
  std::vector<double> correspondence_distances = {1.5, 0.5};
  // Gauss-Newton steps over all stages together.
  int max_iterations = 60;
  // On the point distance (point-to-point) or the plane distance (point-to-plane). Its scale grows
  // with the stage distance (scale * stage / final) so coarse stages are not cut off.
  RobustKernel kernel{RobustKernelType::Huber, 0.1};
  // A stage ends when one step moves less than these (metres, radians); the stages before the last
  // only have to bring the pose into the next one's basin, so they stop at coarse_tolerance_factor
  // times these.
  double translation_tolerance = 1e-5;
  double rotation_tolerance = 1e-5;
  double coarse_tolerance_factor = 30.0;
  // The stages before the last run on an even subset of about this many source points (six
  // unknowns need far fewer), the last on all of them. 0 = always all.
  std::size_t coarse_points = 1500;
  // Fewer points than this in the source or the target is TooFewPoints.
  std::size_t min_points = 10;
  // Fewer matched source points than this share (and than min_points) is TooFewCorrespondences.
  double min_correspondence_ratio = 0.05;
  // A cloud thinner than this share of its largest extent (smallest / largest principal standard
  // deviation) is one plane: Degenerate, its in-plane motion is unobservable.
  double min_thickness_ratio = 0.01;
  // The normal equations (rotation columns scaled by the cloud radius) with a smallest/largest
  // eigenvalue ratio below this are Degenerate (e.g. a single plane for point-to-plane).
  double degeneracy_ratio = 1e-6;
  int threads = 1;  // 0 = all cores

  std::string validate() const;  // "" when valid, else names the field
};

// The target side, built once and reusable for many sources (loop proposals register several
// scans against one). Normals only for point-to-plane (k nearest neighbours).
class IcpTarget {
 public:
  IcpTarget() = default;
  IcpTarget(std::vector<Eigen::Vector3d> points, bool with_normals, int normal_neighbours = 10, int threads = 1);

  const KdTree& tree() const { return tree_; }
  const std::vector<Eigen::Vector3d>& points() const { return tree_.points(); }
  const std::vector<Eigen::Vector3d>& normals() const { return normals_; }
  bool hasNormals() const { return !normals_.empty(); }

 private:
  KdTree tree_;
  std::vector<Eigen::Vector3d> normals_;
};

// Registers `source` onto `target` from `initial_guess` (T_target_source). Point-to-plane needs a
// target with normals (else InvalidOptions). information = J^T W J / sigma^2 at the solution, sigma^2
// the weighted mean squared residual per dimension (floored at (1 mm)^2).
RegistrationResult alignIcp(const std::vector<Eigen::Vector3d>& source, const IcpTarget& target,
                            const geometry::Pose3& initial_guess, const IcpOptions& options);

// Inliers at pose T: source points whose nearest target point lies within max_distance; sets
// inliers, fitness and inlier_rmse of `result`. Same for any `threads`.
void evaluateFitness(const std::vector<Eigen::Vector3d>& source, const KdTree& target, const geometry::Pose3& T,
                     double max_distance, int threads, RegistrationResult& result);

}  // namespace mapstation::registration
