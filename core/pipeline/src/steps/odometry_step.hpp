#pragma once
// The pipeline step "odometry" over every scan of the session, in the session's scan order. With
// an IMU (session.imu_file) it runs the LiDAR-inertial odometry (odometry::LidarInertialOdometry,
// FAST-LIO style), otherwise the LiDAR-only one (odometry::LidarOdometry); option "mode" forces
// either. It returns a patch setting the Odometry pose of every scan and the edges between
// consecutive scans (kind "odometry", T_i^-1 T_i+1, information from the drift model
// session::OdometryDriftModel, not from the registration's JᵀJ, which claims millimetres and
// keeps loop closures from pulling a drifting chain). The LIO
// also writes its IMU-rate trajectory (T_world_lidar at every IMU sample) as the TUM file
// kImuRateTrajectoryFile in the session folder, named in the summary figures.
#include <memory>
#include <string>
#include <nlohmann/json.hpp>

#include "mapstation/geometry/se3.hpp"
#include "mapstation/odometry/lidar_odometry_options.hpp"
#include "mapstation/odometry/lio_options.hpp"
#include "mapstation/options/option_table.hpp"
#include "mapstation/pipeline/step.hpp"
#include "mapstation/session/odometry_edges.hpp"

namespace mapstation::pipeline {

constexpr const char* kImuRateTrajectoryFile = "odometry_lio_imu_rate.tum";

// Options: "mode": "auto" (LIO when the session has an IMU, the default) | "lio" | "lidar-only";
// "lio": an object of LIO fields (max_iterations, convergence, max_correspondence_distance,
// reassociation_distance, point_sigma, kernel_scale, gyro_noise, accel_noise, gyro_bias_walk,
// accel_bias_walk, init_window, max_imu_gap); and the LidarOdometryOptions fields by name
// (min_range, max_range, voxel_size, map_voxel_size, max_points_per_voxel, map_radius,
// initial_threshold, min_motion, min_threshold, icp_max_iterations, icp_convergence,
// plane_neighbours, planarity_ratio, point_to_point_reach, retry_from_previous_pose, deskew,
// deskew_refinements, threads); the edges' drift model as drift_translation_per_metre,
// drift_rotation_per_metre, drift_rotation_per_radian, drift_translation_floor,
// drift_rotation_floor (session::OdometryDriftModel's fields, same names as `mapstation new`'s
// --drift-* flags); plus
// "preset": "default" | "indoor-walking" | "outdoor-vehicle", the base the fields override. The
// preprocessing and map fields (ranges, voxels, map radius, plane fit, deskew) apply to both modes.
// Unknown keys, wrong types and invalid values throw std::invalid_argument naming the key.
enum class OdometryMode { Auto, Lio, LidarOnly };
struct OdometryStepOptions {
  OdometryMode mode = OdometryMode::Auto;
  std::string preset = "default";
  odometry::LidarOdometryOptions lidar;
  // The preprocessing and map fields copied from `lidar`, the "lio" object applied; the
  // extrinsic and gravity are filled in from the session when the step runs.
  odometry::LioOptions lio;
  // The information of the edges between consecutive scans.
  session::OdometryDriftModel drift;
};
// The field table (the keys above; the LIO's as "lio.<name>").
const options::OptionTable<OdometryStepOptions>& odometryStepOptionTable();
OdometryStepOptions odometryStepOptionsFromJson(const nlohmann::json& options);
nlohmann::json odometryStepOptionsToJson(const OdometryStepOptions& options);
// The LiDAR-only part alone (odometryStepOptionsFromJson(options).lidar).
odometry::LidarOdometryOptions odometryOptionsFromJson(const nlohmann::json& options);

// T_imu_lidar from the session settings' "extrinsic" ({"translation": [x, y, z],
// "quaternion_xyzw": [x, y, z, w]}, as `mapstation simulate` writes it). Identity when absent
// (then `note`, when given, says so); std::invalid_argument naming the key when malformed.
geometry::Pose3 imuFromLidarSetting(const nlohmann::json& settings, std::string* note);

// The StepFactory of "odometry" (throws std::invalid_argument for bad options).
std::unique_ptr<Step> makeOdometryStep(const nlohmann::json& options);

}  // namespace mapstation::pipeline
