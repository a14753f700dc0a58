#pragma once
// Settings of the LiDAR-inertial odometry (FAST-LIO style: IMU propagation, per-point undistortion,
// iterated error-state Kalman update with point-to-plane residuals against the local voxel map).
// Plain values with defaults; validate() before use. The preprocessing and map fields mean the same
// as in LidarOdometryOptions (the pipeline step fills both from one set of settings).
#include <string>

#include "mapstation/geometry/se3.hpp"
#include "mapstation/odometry/imu_initializer.hpp"
#include "mapstation/odometry/imu_propagation.hpp"
#include "mapstation/odometry/lidar_odometry_options.hpp"

namespace mapstation::odometry {

struct LioOptions {
  // --- Scan preprocessing and local map (as in LidarOdometryOptions) ----------------------
  double min_range = 0.5;
  double max_range = 100.0;
  double voxel_size = 0.5;      // thinning of the points used in the update
  double map_voxel_size = 0.5;  // the map's hash voxel; the scan enters the map thinned to half of it
  int max_points_per_voxel = 20;
  double map_radius = 100.0;
  int plane_neighbours = 5;
  double planarity_ratio = 0.1;

  // --- Iterated update -------------------------------------------------------------------
  // Gauss-Newton iterations of the iterated Kalman update (each re-linearizes at the new state).
  int max_iterations = 5;
  // Converged when an iteration moves the pose by less than this (metres + radians).
  double convergence = 1e-4;
  // A point whose nearest map point is farther than this has no plane (metres). The IMU prior is
  // good to centimetres, so the gate can be far tighter than the LiDAR-only adaptive one.
  double max_correspondence_distance = 0.5;
  // A point's plane is searched again only when the iteration moved the point farther than this
  // (metres); closer, the plane of the previous search is kept. Searches are most of the cost.
  double reassociation_distance = 0.05;
  // Standard deviation of a point-to-plane residual (metres): the LiDAR measurement noise.
  double point_sigma = 0.03;
  // Geman-McClure scale of the residuals (metres): outliers (moving objects, wrong planes) fade out.
  double kernel_scale = 0.1;

  // --- IMU --------------------------------------------------------------------------------
  ImuNoiseDensities imu_noise;
  ImuInitializerOptions init;
  // Intervals between IMU samples longer than this count as a gap (seconds): the scan is still
  // processed (the measurement is held over the gap) but reported with a warning.
  double max_imu_gap = 0.05;
  // The LiDAR pose in the IMU frame, T_imu_lidar (session settings.extrinsic).
  geometry::Pose3 imu_from_lidar = geometry::Pose3::Identity();

  // --- Motion compensation / output -----------------------------------------------------------
  // Undistort points with their per-point times and the IMU-propagated motion inside the sweep.
  bool deskew = true;
  // Copy the undistorted full-resolution points into every result.
  bool return_deskewed_points = true;

  // Empty when the options are usable, else a sentence naming the first bad field.
  std::string validate() const;

  // The preprocessing and map fields taken from LiDAR-only settings (the rest keeps defaults).
  static LioOptions fromLidarOptions(const LidarOdometryOptions& lidar);
  static LioOptions indoorWalking() { return fromLidarOptions(LidarOdometryOptions::indoorWalking()); }
  static LioOptions outdoorVehicle() { return fromLidarOptions(LidarOdometryOptions::outdoorVehicle()); }
};

}  // namespace mapstation::odometry
