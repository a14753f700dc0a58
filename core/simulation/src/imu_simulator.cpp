#include "mapstation/simulation/imu_simulator.hpp"

#include <cmath>
#include <stdexcept>

#include "mapstation/simulation/random.hpp"

namespace mapstation::simulation {
namespace {

Eigen::Vector3d gaussianVector(Random& random, double sigma) {
  // Drawn even when sigma is 0, so changing one figure never shifts the other streams.
  const double x = random.gaussian(), y = random.gaussian(), z = random.gaussian();
  return sigma * Eigen::Vector3d(x, y, z);
}

bool finiteNonNegative(double x) { return std::isfinite(x) && x >= 0.0; }

}  // namespace

std::string ImuNoise::validate() const {
  for (double x : {gyro_noise_density, accel_noise_density, gyro_bias_random_walk, accel_bias_random_walk,
                   gyro_bias_initial_sigma, accel_bias_initial_sigma}) {
    if (!finiteNonNegative(x)) return "IMU noise figures must be finite and not negative";
  }
  return {};
}

std::string ImuOptions::validate() const {
  if (!(rate >= 1.0 && rate <= 10000.0)) return "IMU rate must be in [1, 10000] Hz";
  if (!(gravity > 0.0) || !std::isfinite(gravity)) return "gravity must be positive";
  return noise.validate();
}

geometry::ImuSample idealImuSample(const MotionState& state, double gravity) {
  geometry::ImuSample sample;
  sample.t = state.t;
  sample.gyro = state.angular_velocity;
  const Eigen::Matrix3d R = state.world_from_body.linear();
  sample.acc = R.transpose() * (state.acceleration + Eigen::Vector3d(0.0, 0.0, gravity));
  return sample;
}

ImuSimulation simulateImu(const SimulatedTrajectory& trajectory, double duration, const ImuOptions& options,
                          std::uint64_t seed) {
  if (const auto why = options.validate(); !why.empty()) throw std::invalid_argument(why);
  if (!(duration >= 0.0) || !std::isfinite(duration)) throw std::invalid_argument("IMU duration must not be negative");
  const ImuNoise& noise = options.noise;
  const double dt = 1.0 / options.rate;
  const auto count = static_cast<std::size_t>(std::floor(duration * options.rate + 1e-9)) + 1;
  Random random(streamSeed(seed, kStreamImu, 0));
  Eigen::Vector3d bg = gaussianVector(random, noise.gyro_bias_initial_sigma);
  Eigen::Vector3d ba = gaussianVector(random, noise.accel_bias_initial_sigma);
  const double gyro_sigma = noise.gyro_noise_density * std::sqrt(options.rate);
  const double accel_sigma = noise.accel_noise_density * std::sqrt(options.rate);
  const double gyro_walk = noise.gyro_bias_random_walk * std::sqrt(dt);
  const double accel_walk = noise.accel_bias_random_walk * std::sqrt(dt);

  ImuSimulation out;
  out.samples.reserve(count);
  out.gyro_bias.reserve(count);
  out.accel_bias.reserve(count);
  for (std::size_t k = 0; k < count; ++k) {
    // k / rate rather than a running sum, so sample times carry no accumulated rounding.
    const double t = static_cast<double>(k) / options.rate;
    geometry::ImuSample sample = idealImuSample(trajectory.state(t), options.gravity);
    sample.gyro += bg + gaussianVector(random, gyro_sigma);
    sample.acc += ba + gaussianVector(random, accel_sigma);
    out.samples.push_back(sample);
    out.gyro_bias.push_back(bg);
    out.accel_bias.push_back(ba);
    bg += gaussianVector(random, gyro_walk);
    ba += gaussianVector(random, accel_walk);
  }
  return out;
}

}  // namespace mapstation::simulation
