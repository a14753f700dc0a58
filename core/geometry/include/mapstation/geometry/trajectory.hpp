#pragma once
// Timestamped poses (a trajectory) and IMU samples, in SI units.
#include <Eigen/Core>
#include <vector>

#include "mapstation/geometry/se3.hpp"

namespace mapstation::geometry {

struct StampedPose {
  double t = 0.0;  // seconds
  Pose3 pose = Pose3::Identity();
};
using Trajectory = std::vector<StampedPose>;

struct ImuSample {
  double t = 0.0;                           // seconds
  Eigen::Vector3d gyro = Eigen::Vector3d::Zero();  // rad/s
  Eigen::Vector3d acc = Eigen::Vector3d::Zero();   // m/s^2 (specific force, includes gravity)
  int imu_id = 0;
};
using ImuStream = std::vector<ImuSample>;

// Standard gravity, used to convert accelerations given in g.
constexpr double kStandardGravity = 9.80665;

}  // namespace mapstation::geometry
