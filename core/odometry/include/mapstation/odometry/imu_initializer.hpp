#pragma once
// Start-up of the inertial filter from the first IMU samples. Standing still, the accelerometer
// measures only gravity (its direction in the IMU frame gives roll and pitch) and the gyro only its
// bias; both are averaged over a window. When the platform moves during the window the averages
// are biased by the motion: the result says so, and the filter then starts with wide
// uncertainties on gravity and the gyro bias so the LiDAR updates can pull them in.
#include <Eigen/Core>
#include <string>

#include "mapstation/geometry/trajectory.hpp"

namespace mapstation::odometry {

struct ImuInitializerOptions {
  // Length of the window averaged, from the first sample (seconds).
  double window = 1.0;
  // The window counts as static when the per-axis standard deviation of the gyro stays below
  // gyro_std_max (rad/s), that of the specific force below accel_std_max (m/s^2), and the mean
  // rate below gyro_mean_max (a static gyro measures only its bias, typically < 0.02 rad/s).
  double gyro_std_max = 0.02;
  double accel_std_max = 0.1;
  double gyro_mean_max = 0.05;
  // Fewer samples than this in the window: no initialization (too little to average).
  int min_samples = 10;
  // Local gravity magnitude (m/s^2).
  double gravity = geometry::kStandardGravity;

  std::string validate() const;
};

struct ImuInitialization {
  bool ok = false;       // false: too few samples (message says why)
  bool is_static = false;
  std::string message = "initialization was not run";
  int samples = 0;
  double window_begin = 0.0, window_end = 0.0;  // times of the first and last sample used
  // Gravity in the IMU frame (magnitude options.gravity, opposite to the mean specific force).
  Eigen::Vector3d gravity_imu = Eigen::Vector3d(0.0, 0.0, -geometry::kStandardGravity);
  // The mean gyro rate when static (the bias), zero when moving (the mean is then motion).
  Eigen::Vector3d gyro_bias = Eigen::Vector3d::Zero();
  Eigen::Vector3d gyro_std = Eigen::Vector3d::Zero(), accel_std = Eigen::Vector3d::Zero();
  double accel_norm = 0.0;  // |mean specific force|, ~gravity when static and the scale is right
};

// Uses the samples in [samples.front().t, samples.front().t + window] (sorted by time).
ImuInitialization initializeFromImu(const geometry::ImuStream& samples, const ImuInitializerOptions& options = {});

}  // namespace mapstation::odometry
