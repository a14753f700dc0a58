#include "mapstation/odometry/lio_options.hpp"

#include <cmath>

#include "mapstation/odometry/voxel_hash_map.hpp"

namespace mapstation::odometry {
namespace {

bool positive(double v) { return std::isfinite(v) && v > 0.0; }
bool nonNegative(double v) { return std::isfinite(v) && v >= 0.0; }

}  // namespace

std::string LioOptions::validate() const {
  if (!std::isfinite(min_range) || min_range < 0.0) return "min_range must be finite and >= 0";
  if (!positive(max_range) || !(max_range > min_range)) return "max_range must be larger than min_range";
  if (!positive(voxel_size)) return "voxel_size must be positive";
  if (!positive(map_voxel_size)) return "map_voxel_size must be positive";
  if (max_points_per_voxel < 1 || max_points_per_voxel > 1000) return "max_points_per_voxel must be in [1, 1000]";
  if (!positive(map_radius) || map_radius < map_voxel_size) return "map_radius must be at least one map voxel";
  if (plane_neighbours < 3 || plane_neighbours > VoxelHashMap::kMaxNeighbours) {
    return "plane_neighbours must be in [3, " + std::to_string(VoxelHashMap::kMaxNeighbours) + "]";
  }
  if (!(planarity_ratio > 0.0 && planarity_ratio < 1.0)) return "planarity_ratio must be in (0, 1)";
  if (max_iterations < 1 || max_iterations > 100) return "lio max_iterations must be in [1, 100]";
  if (!positive(convergence)) return "lio convergence must be positive";
  if (!positive(max_correspondence_distance)) return "lio max_correspondence_distance must be positive";
  if (!nonNegative(reassociation_distance)) return "lio reassociation_distance must be >= 0";
  if (!positive(point_sigma)) return "lio point_sigma must be positive";
  if (!positive(kernel_scale)) return "lio kernel_scale must be positive";
  if (!positive(imu_noise.gyro_noise) || !positive(imu_noise.accel_noise) || !positive(imu_noise.gyro_bias_walk) ||
      !positive(imu_noise.accel_bias_walk)) {
    return "lio IMU noise densities (gyro_noise, accel_noise, gyro_bias_walk, accel_bias_walk) must be positive";
  }
  if (const std::string why = init.validate(); !why.empty()) return "lio " + why;
  if (!positive(max_imu_gap)) return "lio max_imu_gap must be positive";
  if (!geometry::isValidPose(imu_from_lidar)) return "the IMU-LiDAR extrinsic is not a valid pose";
  return {};
}

LioOptions LioOptions::fromLidarOptions(const LidarOdometryOptions& lidar) {
  LioOptions o;
  o.min_range = lidar.min_range;
  o.max_range = lidar.max_range;
  // 0 asks the LiDAR-only odometry to size its voxels from the data; the filter keeps the 1 m the
  // LiDAR-only default was before that (what its IMU-driven updates were measured with).
  constexpr double kFormerDefault = 1.0;
  o.voxel_size = lidar.voxel_size > 0.0 ? lidar.voxel_size : kFormerDefault;
  o.map_voxel_size = lidar.map_voxel_size > 0.0 ? lidar.map_voxel_size : kFormerDefault;
  o.max_points_per_voxel = lidar.max_points_per_voxel;
  o.map_radius = lidar.map_radius;
  o.plane_neighbours = lidar.plane_neighbours;
  o.planarity_ratio = lidar.planarity_ratio;
  o.deskew = lidar.deskew;
  o.return_deskewed_points = lidar.return_deskewed_points;
  return o;
}

}  // namespace mapstation::odometry
