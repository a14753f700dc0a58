#pragma once
// Scan-to-map registration: robust Gauss-Newton on SE(3) over point-to-plane residuals (planes
// fitted to the k nearest map points) with a point-to-point fallback where no plane fits.
#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <vector>

#include "mapstation/geometry/se3.hpp"
#include "mapstation/odometry/icp_residuals.hpp"
#include "mapstation/odometry/voxel_hash_map.hpp"

namespace mapstation::odometry {

struct ScanToMapIcpOptions {
  // A source point whose nearest map point is farther than this has no correspondence (metres).
  double max_correspondence_distance = 1.0;
  // Final Geman-McClure scale c (metres): residuals well above it barely count. The first round
  // uses the correspondence distance and the scale shrinks threefold per round down to this.
  double kernel_scale = 0.1;
  // Association rounds (nearest-neighbour searches); each is followed by a few Gauss-Newton
  // steps on the fixed matches, which cost far less than a search.
  int max_iterations = 50;
  int steps_per_association = 3;
  // Association rounds at most at each kernel scale above the final one (the graduated kernel
  // moves on when the pose settles or after this many rounds).
  int max_rounds_per_scale = 1000;
  // Converged when a round at the final kernel scale moves the pose by less than this
  // (|log(T_before^-1 T_after)|, metres and radians together).
  double convergence = 1e-4;
  int plane_neighbours = 5;     // k of the plane fit, 3..VoxelHashMap::kMaxNeighbours
  double planarity_ratio = 0.1;  // see fitLocalPlane
  // Where no plane fits, a point-to-point residual is used if the nearest map point is at most
  // this far (metres); farther, the gap between map samples would bias it. 0 disables it.
  double max_point_to_point_distance = 0.5;
  // Fewer correspondences than this and the problem is not trusted (6 unknowns need margin).
  std::size_t min_correspondences = 10;
  // Degeneracy (Zhang, Kaess & Singh, ICRA 2016): the eigenvalues of J^T W J, with rotations
  // counted as the motion they cause at the scan's mean range, are compared with the largest; a
  // direction below this fraction of it is not constrained by the scan (a corridor's axis, a
  // view of the floor alone) and the Gauss-Newton step leaves the pose unchanged along it, so the
  // guess (the motion model) holds there instead of noise. 0 turns the check off.
  double degeneracy_ratio = 2e-3;
  // 1: serial reference path; 0: all hardware threads; n: a TBB arena of n threads for this call.
  int threads = 1;
};

struct ScanToMapIcpResult {
  bool ok = false;  // false: too few correspondences or a singular / non-finite step
  std::string message = "registration was not run";
  geometry::Pose3 pose = geometry::Pose3::Identity();  // T_world_scan
  bool converged = false;  // the step fell below `convergence` before max_iterations
  int iterations = 0;  // association rounds
  std::size_t source_points = 0;
  std::size_t correspondences = 0;        // at the final pose
  std::size_t plane_correspondences = 0;  // of which point-to-plane
  double fitness = 0.0;  // correspondences / source points
  double rmse = 0.0;     // of the residuals of the correspondences (metres, per component)
  // Mean robust cost per source point at the final kernel scale, an unmatched point counting as
  // the kernel's plateau c^2 / 2, at the guess and at the result: comparable between runs from
  // different guesses (lower is better).
  double initial_score = 0.0, score = 0.0;
  // J^T W J at the final pose, over the right perturbation (x, y, z, rx, ry, rz).
  geometry::Matrix6d hessian = geometry::Matrix6d::Zero();
  // hessian / residual_variance: the Gauss-Newton inverse covariance of the pose, in 1/m^2 and
  // 1/rad^2 units. Optimistic (residuals are treated as independent), like every ICP estimate.
  geometry::Matrix6d information = geometry::Matrix6d::Zero();
  double residual_variance = 0.0;  // weighted mean squared residual, floored at (1 mm)^2
  // Directions found unconstrained at the final pose (see degeneracy_ratio), and the smallest
  // eigenvalue ratio seen there (1 for an isotropically constrained scan).
  int degenerate_directions = 0;
  double min_eigenvalue_ratio = 1.0;
  int threads_used = 1;
};

// The map around a query point as every scan-to-map matcher here sees it: the k nearest map points
// within `support` of q, classified; when they do not make a plane and all k were found, 4k are
// searched and classified again (the k nearest points of a sparsely sampled surface often lie on
// one scan line, while a few more reach the neighbouring lines).
struct MapNeighbourhood {
  int found = 0;  // neighbours used for the shape (0: none within support)
  double nearest_squared = 0.0;
  Eigen::Vector3d nearest = Eigen::Vector3d::Zero();
  Neighbourhood shape;
};
MapNeighbourhood lookupNeighbourhood(const VoxelHashMap& map, const Eigen::Vector3d& q, int k, double support,
                                     double planarity_ratio);

// The Gauss-Newton step -H^-1 g restricted to the directions H constrains (see degeneracy_ratio);
// `lever` (metres) converts rotations to displacements for the comparison. Sets `degenerate`
// (directions left out) and `min_ratio` when non-null; an empty vector (NaN) when H is singular in
// every direction or not finite.
geometry::Vector6d constrainedStep(const geometry::Matrix6d& H, const geometry::Vector6d& g, double lever, double ratio,
                                   int* degenerate = nullptr, double* min_ratio = nullptr);

ScanToMapIcpResult alignScanToMap(const std::vector<Eigen::Vector3d>& source, const VoxelHashMap& map,
                                  const geometry::Pose3& initial_guess, const ScanToMapIcpOptions& options);

}  // namespace mapstation::odometry
