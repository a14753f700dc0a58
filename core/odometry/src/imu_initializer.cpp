#include "mapstation/odometry/imu_initializer.hpp"

#include <cmath>
#include <cstdio>

namespace mapstation::odometry {

std::string ImuInitializerOptions::validate() const {
  if (!(window > 0.0) || !std::isfinite(window)) return "init_window must be positive";
  if (!(gyro_std_max > 0.0) || !(accel_std_max > 0.0) || !(gyro_mean_max > 0.0)) {
    return "the static thresholds must be positive";
  }
  if (min_samples < 2) return "init_min_samples must be >= 2";
  if (!(gravity > 0.0) || !std::isfinite(gravity)) return "gravity must be positive";
  return {};
}

ImuInitialization initializeFromImu(const geometry::ImuStream& samples, const ImuInitializerOptions& o) {
  ImuInitialization r;
  if (samples.empty()) {
    r.message = "no IMU samples";
    return r;
  }
  const double begin = samples.front().t, end = begin + o.window;
  Eigen::Vector3d gyro_sum = Eigen::Vector3d::Zero(), acc_sum = Eigen::Vector3d::Zero();
  Eigen::Vector3d gyro_sq = Eigen::Vector3d::Zero(), acc_sq = Eigen::Vector3d::Zero();
  for (const auto& s : samples) {
    if (s.t > end) break;
    gyro_sum += s.gyro;
    acc_sum += s.acc;
    gyro_sq += s.gyro.cwiseProduct(s.gyro);
    acc_sq += s.acc.cwiseProduct(s.acc);
    r.window_end = s.t;
    ++r.samples;
  }
  r.window_begin = begin;
  if (r.samples < o.min_samples) {
    char text[160];
    std::snprintf(text, sizeof text, "only %d IMU samples in the first %.2f s (need %d)", r.samples, o.window,
                  o.min_samples);
    r.message = text;
    return r;
  }
  const double n = r.samples;
  const Eigen::Vector3d gyro_mean = gyro_sum / n, acc_mean = acc_sum / n;
  r.gyro_std = (gyro_sq / n - gyro_mean.cwiseProduct(gyro_mean)).cwiseMax(0.0).cwiseSqrt();
  r.accel_std = (acc_sq / n - acc_mean.cwiseProduct(acc_mean)).cwiseMax(0.0).cwiseSqrt();
  r.accel_norm = acc_mean.norm();
  if (!(r.accel_norm > 0.1 * o.gravity)) {
    r.message = "mean specific force is nearly zero: no gravity direction (is the accelerometer in g, not m/s^2?)";
    return r;
  }
  r.gravity_imu = -acc_mean / r.accel_norm * o.gravity;
  r.is_static = r.gyro_std.maxCoeff() < o.gyro_std_max && r.accel_std.maxCoeff() < o.accel_std_max &&
                gyro_mean.norm() < o.gyro_mean_max;
  r.gyro_bias = r.is_static ? gyro_mean : Eigen::Vector3d::Zero();
  r.ok = true;
  char text[256];
  if (r.is_static) {
    std::snprintf(text, sizeof text, "static start: gravity and gyro bias from %d samples over %.2f s (|f| %.3f m/s^2)",
                  r.samples, r.window_end - r.window_begin, r.accel_norm);
  } else {
    std::snprintf(text, sizeof text,
                  "not static at start (gyro std %.3f rad/s, accel std %.3f m/s^2): gravity from the mean specific "
                  "force, gyro bias 0, both left to the filter",
                  r.gyro_std.maxCoeff(), r.accel_std.maxCoeff());
  }
  r.message = text;
  return r;
}

}  // namespace mapstation::odometry
