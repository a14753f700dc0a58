#pragma once
// Continuous-time scan-to-map registration: the pose at the scan end AND the constant body-frame
// velocity over the sweep are estimated together (12 unknowns), so a scan's intra-scan motion comes
// from its own geometry against the map instead of from neighbouring poses (as in CT-ICP, Dellenbach
// et al., ICRA 2022, with its two poses tied by a constant twist). Point i, measured at offset
// t_i <= t_end, lands in the world at q_i = T_end exp((t_i - t_end) v) p_i (ScanDeskewer's model);
// residuals are point-to-plane against planes fitted to the k nearest map points.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "mapstation/geometry/se3.hpp"
#include "mapstation/odometry/voxel_hash_map.hpp"

namespace mapstation::odometry {

struct ContinuousAlignmentOptions {
  // Nearest map point farther than this: no correspondence (metres). The robust kernel starts at
  // a third of it and shrinks threefold per converged round down to kernel_scale.
  double max_correspondence_distance = 1.0;
  double kernel_scale = 0.05;
  int max_iterations = 100;     // Gauss-Newton iterations, each with a fresh association
  double convergence = 1e-5;   // |step| of pose and sweep motion (metres + radians) at the final scale
  int plane_neighbours = 5;
  double planarity_ratio = 0.1;
  std::size_t min_correspondences = 30;

  std::string validate() const;
};

struct ContinuousAlignmentResult {
  bool ok = false;
  std::string message = "alignment was not run";
  geometry::Pose3 pose = geometry::Pose3::Identity();            // T_world_scan at the scan end
  geometry::Vector6d velocity = geometry::Vector6d::Zero();      // body twist per second (rho, phi)
  bool converged = false;
  int iterations = 0;
  std::size_t correspondences = 0;
  double rmse = 0.0;  // point-to-plane, metres
};

// `times`: one offset per point (seconds, the latest is the scan end). Throws std::invalid_argument
// for mismatched sizes or invalid options.
ContinuousAlignmentResult alignScanContinuous(const std::vector<Eigen::Vector3d>& points,
                                              const std::vector<double>& times, const VoxelHashMap& map,
                                              const geometry::Pose3& pose_guess,
                                              const geometry::Vector6d& velocity_guess,
                                              const ContinuousAlignmentOptions& options = {});

}  // namespace mapstation::odometry
