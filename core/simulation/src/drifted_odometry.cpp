#include "mapstation/simulation/drifted_odometry.hpp"

#include <cmath>
#include <stdexcept>

#include "mapstation/geometry/se3.hpp"
#include "mapstation/simulation/random.hpp"

namespace mapstation::simulation {

std::string DriftedOdometryOptions::validate() const {
  const auto bad = [](double v) { return !std::isfinite(v) || v < 0.0; };
  if (bad(scale)) return "drift scale must be a finite number >= 0";
  if (bad(heading_rate)) return "drift heading_rate must be a finite number >= 0";
  if (bad(heading_rate_walk)) return "drift heading_rate_walk must be a finite number >= 0";
  if (bad(tilt_rate)) return "drift tilt_rate must be a finite number >= 0";
  if (bad(bias_spread) || bias_spread > 1.0) return "drift bias_spread must lie in [0, 1]";
  if (bad(tilt_rate_walk)) return "drift tilt_rate_walk must be a finite number >= 0";
  if (bad(scale_error_sigma)) return "drift scale_error_sigma must be a finite number >= 0";
  if (bad(translation_noise_per_sqrt_metre)) return "drift translation_noise_per_sqrt_metre must be a finite number >= 0";
  if (bad(rotation_noise_per_sqrt_metre)) return "drift rotation_noise_per_sqrt_metre must be a finite number >= 0";
  return "";
}

geometry::Trajectory driftedTrajectory(const geometry::Trajectory& truth, const DriftedOdometryOptions& options) {
  if (const std::string problem = options.validate(); !problem.empty()) throw std::invalid_argument(problem);
  geometry::Trajectory out;
  out.reserve(truth.size());
  if (truth.empty()) return out;
  Random random(streamSeed(options.seed, kStreamDrift, 0));
  const double k = options.scale;
  // The biases, drawn first and in a fixed order so the result depends on the seed only.
  const double scale_error = k * options.scale_error_sigma * random.gaussian();
  // A magnitude within +-bias_spread of `rate`, with a random sign.
  const auto bias = [&](double rate) {
    const double magnitude = rate * (1.0 + options.bias_spread * (2.0 * random.uniform() - 1.0));
    return random.uniform() < 0.5 ? -k * magnitude : k * magnitude;
  };
  Eigen::Vector3d rate_bias;  // roll, pitch, yaw rates, rad/m
  rate_bias(0) = bias(options.tilt_rate);
  rate_bias(1) = bias(options.tilt_rate);
  rate_bias(2) = bias(options.heading_rate);
  const Eigen::Vector3d rate_walk(k * options.tilt_rate_walk, k * options.tilt_rate_walk, k * options.heading_rate_walk);

  out.push_back(truth.front());
  geometry::Pose3 drifted = truth.front().pose;
  for (std::size_t i = 1; i < truth.size(); ++i) {
    geometry::Pose3 step = geometry::relativePose(truth[i - 1].pose, truth[i].pose);
    const double d = step.translation().norm();
    const double root_d = std::sqrt(d);
    step.translation() *= 1.0 + scale_error;
    for (int a = 0; a < 3; ++a) rate_bias(a) += rate_walk(a) * root_d * random.gaussian();
    geometry::Vector6d xi;
    const double t = k * options.translation_noise_per_sqrt_metre * root_d;
    const double r = k * options.rotation_noise_per_sqrt_metre * root_d;
    for (int a = 0; a < 3; ++a) xi(a) = t * random.gaussian();
    for (int a = 0; a < 3; ++a) xi(3 + a) = rate_bias(a) * d + r * random.gaussian();
    drifted = drifted * step * geometry::se3Exp(xi);
    out.push_back({truth[i].t, drifted});
  }
  return out;
}

}  // namespace mapstation::simulation
