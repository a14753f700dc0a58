#pragma once
// The pipeline step "odometry": LiDAR-only odometry over every scan of the session, in the
// session's scan order. It reads the scans, registers them one after the other
// (odometry::LidarOdometry) and returns a patch setting the Odometry pose of every scan and the
// edges between consecutive scans (kind "odometry", T_i^-1 T_i+1, information from ICP).
// The IMU is not used yet, even when the session has one: the inertial mode lands later.
#include <memory>
#include <nlohmann/json.hpp>

#include "mapstation/odometry/lidar_odometry_options.hpp"
#include "mapstation/pipeline/step.hpp"

namespace mapstation::pipeline {

// Options: an object of LidarOdometryOptions fields by name (min_range, max_range, voxel_size,
// map_voxel_size, max_points_per_voxel, map_radius, initial_threshold, min_motion,
// min_threshold, icp_max_iterations, icp_convergence, plane_neighbours, planarity_ratio,
// point_to_point_reach, retry_from_previous_pose, deskew, deskew_refinements, threads), plus
// "preset": "default" | "indoor-walking" | "outdoor-vehicle", the base the fields override.
// Unknown keys, wrong types and invalid values throw std::invalid_argument naming the key.
odometry::LidarOdometryOptions odometryOptionsFromJson(const nlohmann::json& options);
nlohmann::json odometryOptionsToJson(const odometry::LidarOdometryOptions& options, const std::string& preset);

// The StepFactory of "odometry" (throws std::invalid_argument for bad options).
std::unique_ptr<Step> makeOdometryStep(const nlohmann::json& options);

}  // namespace mapstation::pipeline
