#pragma once
// A drifting copy of a ground-truth trajectory: what a LiDAR odometry without loop closure
// reports. Benchmarks import it (`mapstation new --odometry`) and measure how far the back end
// (loops, pose graph, refinement) brings it back to the truth.
//
// Model: real odometry drifts smoothly. Its local motion is accurate to about 1 % (consecutive
// scans register well), but small biases integrate over the drive: a heading-rate bias (a
// gyro-like yaw error per metre, from a slightly wrong calibration or a map that bends), a
// smaller tilt-rate bias (roll, pitch) and a scale error. Here each bias is a seeded constant plus
// a slow random walk along the path (so it varies over tens of metres, never from scan to scan),
// and each step gets a tiny white registration noise on top:
//   D_0 = T_0,  D_i = D_(i-1) S_i exp(xi_i),  S_i = T_(i-1)^-1 T_i with its translation scaled by (1 + s)
//   xi_i = (n_t, b_roll d_i, b_pitch d_i, b_yaw d_i) + white noise,  d_i = |translation of S_i|.
// A heading-rate bias b gives a heading error b L and a lateral error about b L^2 / 2 after L
// metres, but only b * 10 m of rotation over any 10 m: the error grows over the drive while the
// local motion stays right. Independent of the pose rate (everything is per metre).
#include <cstdint>
#include <string>

#include "mapstation/geometry/trajectory.hpp"

namespace mapstation::simulation {

struct DriftedOdometryOptions {
  std::uint64_t seed = 1;  // the same seed gives the same drift, bit for bit
  // Multiplies every bias and sigma below: 1 gives about 0.75 m ATE (SE(3)-aligned, RMSE; 0.66 m
  // for seed 1) after a 180 s garage drive (176 m, two laps), 0.6 m after 120 s, with at most
  // 1.4 % and 1.1 deg of error over any 10 m (means and worst of seeds 1..10, printed by
  // drifted_odometry_test); 0 returns the truth itself.
  double scale = 1.0;
  // Heading-rate bias (yaw about the body z axis per metre driven), rad/m: its initial magnitude
  // is this within +-bias_spread (uniform), with a random sign; a Gaussian draw would now and then
  // give a bias two or three times larger, which no tuned odometry has. 0.0016 rad/m = 0.9 deg
  // over 10 m, 16 deg over the 180 m drive.
  double heading_rate = 0.0016;
  // ... and it then random-walks along the path with this sigma (rad/m per √m), so it changes
  // over tens of metres (a map bending one way in one corridor, the other way in the next).
  double heading_rate_walk = 0.00002;
  // Roll and pitch rate biases, the same way (magnitude, then walk): smaller, a gravity-aligned
  // odometry keeps them better.
  double tilt_rate = 0.0001;
  double tilt_rate_walk = 0.00001;
  double bias_spread = 0.1;  // the initial magnitudes vary by this fraction, in [0, 1]
  // Scale error of the translations (a fraction, drawn once): 0.3 % = 3 cm over 10 m.
  double scale_error_sigma = 0.005;
  // White noise per step, m/√m per axis and rad/√m per axis: registration jitter, millimetres.
  double translation_noise_per_sqrt_metre = 0.002;
  double rotation_noise_per_sqrt_metre = 0.0002;

  std::string validate() const;  // "" when usable
};

// `truth` with the drift above applied (same times, same size; the first pose is kept). Throws
// std::invalid_argument for options that do not validate().
geometry::Trajectory driftedTrajectory(const geometry::Trajectory& truth, const DriftedOdometryOptions& options = {});

}  // namespace mapstation::simulation
