#pragma once
// IMU measurements consistent with a SimulatedTrajectory, with MEMS-style errors:
//   gyro  = omega_body + b_g + n_g
//   accel = R^T (a + g e_z) + b_a + n_a      (specific force; g e_z cancels gravity at rest)
// n_* is white noise of the given density (discrete std = density * sqrt(rate)); the biases
// start from a random draw and follow a random walk (step std = random_walk * sqrt(dt)).
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "mapstation/geometry/trajectory.hpp"
#include "mapstation/simulation/trajectory.hpp"

namespace mapstation::simulation {

// Continuous-time figures as on a datasheet (Kalibr's names); all zero means a perfect IMU.
struct ImuNoise {
  double gyro_noise_density = 0.0;        // rad/s/sqrt(Hz)
  double accel_noise_density = 0.0;       // m/s^2/sqrt(Hz)
  double gyro_bias_random_walk = 0.0;     // rad/s^2/sqrt(Hz)
  double accel_bias_random_walk = 0.0;    // m/s^3/sqrt(Hz)
  double gyro_bias_initial_sigma = 0.0;   // rad/s, per-axis std of the turn-on bias
  double accel_bias_initial_sigma = 0.0;  // m/s^2

  std::string validate() const;  // empty when every figure is finite and >= 0
};

struct ImuOptions {
  double rate = 200.0;  // Hz
  double gravity = geometry::kStandardGravity;
  ImuNoise noise;

  std::string validate() const;
};

struct ImuSimulation {
  geometry::ImuStream samples;
  // The true biases at each sample (ground truth for evaluating bias estimation).
  std::vector<Eigen::Vector3d> gyro_bias, accel_bias;
};

// The noise-free, bias-free measurement at one state.
geometry::ImuSample idealImuSample(const MotionState& state, double gravity);

// Samples at t_k = k / rate for every t_k in [0, duration] (both ends included). The noise
// stream is seeded from `seed` alone, so the result does not depend on any other output.
ImuSimulation simulateImu(const SimulatedTrajectory& trajectory, double duration, const ImuOptions& options,
                          std::uint64_t seed);

}  // namespace mapstation::simulation
