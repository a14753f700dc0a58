#pragma once
// The ground-truth motion of the simulated platform, defined analytically so that position,
// orientation, velocity, acceleration and angular rate are exact at any time t:
//  - position in the floor plane follows a ClosedPath at arc length s(t);
//  - s(t) stands still for still_time (IMU initialisation), then speeds up smoothly from rest
//    (raised-cosine speed, so the acceleration is continuous) and cruises at `speed`;
//  - heading follows the path tangent; roll, pitch and height wobble with the distance
//    travelled, like a platform rolling over an uneven floor.
// The pose is world_from_body, where the body frame is the IMU's (x forward, y left, z up).
#include <Eigen/Core>
#include <string>

#include "mapstation/geometry/se3.hpp"
#include "mapstation/simulation/closed_path.hpp"

namespace mapstation::simulation {

// Each channel is amplitude * (sin(2 pi s / l1 + p1) + sin(2 pi s / l2 + p2)) / 2 of the
// distance s, with fixed phases: two incommensurate wavelengths keep laps from repeating.
struct FloorBumps {
  double roll_amplitude_deg = 0.6;
  double pitch_amplitude_deg = 0.8;
  double height_amplitude = 0.01;  // metres
  Eigen::Vector2d roll_wavelengths{3.1, 7.3};  // metres
  Eigen::Vector2d pitch_wavelengths{2.3, 5.9};
  Eigen::Vector2d height_wavelengths{1.7, 4.3};
};

struct TrajectoryOptions {
  PathOptions path;
  double speed = 1.0;       // cruising speed, m/s (walking)
  double height = 1.0;      // body height above the floor, metres
  double still_time = 2.0;  // seconds standing still at the start
  // Duration of the smooth start; the peak acceleration is speed * pi / (2 accel_time),
  // 0.39 m/s^2 for 1 m/s over 4 s.
  double accel_time = 4.0;
  FloorBumps bumps;

  std::string validate() const;  // empty when valid
};

struct MotionState {
  double t = 0.0;
  double distance = 0.0;  // arc length travelled along the path
  geometry::Pose3 world_from_body = geometry::Pose3::Identity();
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();          // world frame, m/s
  Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();      // world frame, m/s^2, gravity excluded
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();  // body frame, rad/s
};

class SimulatedTrajectory {
 public:
  // Throws std::invalid_argument when the options are not valid.
  explicit SimulatedTrajectory(const TrajectoryOptions& options);

  MotionState state(double t) const;
  // Distance travelled s(t) and its first two time derivatives.
  void distanceProfile(double t, double& s, double& s_dot, double& s_ddot) const;

  const ClosedPath& path() const { return path_; }
  const TrajectoryOptions& options() const { return options_; }

 private:
  TrajectoryOptions options_;
  ClosedPath path_;
};

// The extremes over [0, duration], sampled every dt: to check a scenario is realistic.
struct TrajectoryLimits {
  double max_speed = 0.0;          // m/s
  double max_acceleration = 0.0;   // m/s^2, norm of the world acceleration
  double max_yaw_rate = 0.0;       // rad/s
  double max_angular_rate = 0.0;   // rad/s, norm of the body rate
  double max_roll = 0.0, max_pitch = 0.0;  // rad, absolute
  double distance = 0.0;           // metres travelled
};
TrajectoryLimits measureLimits(const SimulatedTrajectory& trajectory, double duration, double dt = 0.01);

}  // namespace mapstation::simulation
