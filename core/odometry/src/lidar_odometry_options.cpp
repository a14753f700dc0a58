#include "mapstation/odometry/lidar_odometry_options.hpp"

#include <algorithm>
#include <cmath>

#include "mapstation/odometry/voxel_hash_map.hpp"

namespace mapstation::odometry {
namespace {

bool positive(double v) { return std::isfinite(v) && v > 0.0; }

}  // namespace

std::string LidarOdometryOptions::validate() const {
  if (!std::isfinite(min_range) || min_range < 0.0) return "min_range must be finite and >= 0";
  if (!positive(max_range)) return "max_range must be positive";
  if (!(max_range > min_range)) return "max_range must be larger than min_range";
  const auto automatic = [](double v) { return v == 0.0; };
  if (!automatic(voxel_size) && !positive(voxel_size)) return "voxel_size must be positive (or 0: automatic)";
  if (!automatic(map_voxel_size) && !positive(map_voxel_size)) return "map_voxel_size must be positive (or 0: automatic)";
  if (voxel_size > max_range) return "voxel_size must be smaller than max_range";
  if (!positive(reach_speed)) return "reach_speed must be positive";
  if (!positive(density_factor)) return "density_factor must be positive";
  if (max_points_per_voxel < 1 || max_points_per_voxel > 1000) return "max_points_per_voxel must be in [1, 1000]";
  if (!positive(map_radius)) return "map_radius must be positive";
  if (map_radius < std::max(map_voxel_size, 3.0)) return "map_radius must be at least one map voxel";
  if (!positive(initial_threshold)) return "initial_threshold must be positive";
  if (!std::isfinite(min_motion) || min_motion < 0.0) return "min_motion must be finite and >= 0";
  if (!positive(min_threshold)) return "min_threshold must be positive";
  if (min_threshold > initial_threshold) return "min_threshold must not exceed initial_threshold";
  if (icp_max_iterations < 1) return "icp_max_iterations must be >= 1";
  if (!positive(icp_convergence)) return "icp_convergence must be positive";
  if (plane_neighbours < 3 || plane_neighbours > VoxelHashMap::kMaxNeighbours) {
    return "plane_neighbours must be in [3, " + std::to_string(VoxelHashMap::kMaxNeighbours) + "]";
  }
  if (!std::isfinite(planarity_ratio) || planarity_ratio <= 0.0 || planarity_ratio >= 1.0) {
    return "planarity_ratio must be in (0, 1)";
  }
  if (!std::isfinite(point_to_point_reach) || point_to_point_reach < 0.0 || point_to_point_reach > 3.0) {
    return "point_to_point_reach must be in [0, 3] map voxels";
  }
  if (!std::isfinite(degeneracy_ratio) || degeneracy_ratio < 0.0 || degeneracy_ratio >= 1.0) {
    return "degeneracy_ratio must be in [0, 1)";
  }
  if (!positive(max_prediction_interval)) return "max_prediction_interval must be positive";
  if (deskew_refinements < 0 || deskew_refinements > 10) return "deskew_refinements must be in [0, 10]";
  if (threads < 0) return "threads must be >= 0 (0 = all hardware threads)";
  return {};
}

double LidarOdometryOptions::autoMapVoxelSize(double median_spacing, double median_interval) const {
  constexpr double kMin = 0.2, kMax = 3.0;
  double size = density_factor * std::max(0.0, median_spacing);
  if (median_interval > 0.0) size = std::max(size, reach_speed * median_interval);
  return std::clamp(size, kMin, kMax);
}

LidarOdometryOptions LidarOdometryOptions::indoorWalking() {
  LidarOdometryOptions o;
  o.min_range = 0.3;
  o.max_range = 30.0;
  o.voxel_size = 0.3;
  o.map_voxel_size = 0.3;
  o.map_radius = 40.0;
  o.initial_threshold = 1.0;
  o.min_motion = 0.05;
  o.min_threshold = 0.15;
  return o;
}

LidarOdometryOptions LidarOdometryOptions::outdoorVehicle() {
  LidarOdometryOptions o;
  o.min_range = 2.0;  // the vehicle body
  o.max_range = 120.0;
  o.voxel_size = 1.5;
  o.map_voxel_size = 1.5;
  o.map_radius = 120.0;
  o.initial_threshold = 3.0;
  o.min_motion = 0.1;
  o.min_threshold = 0.5;
  return o;
}

}  // namespace mapstation::odometry
