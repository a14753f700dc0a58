#pragma once
// A drifting copy of a ground-truth trajectory: what a LiDAR odometry without loop closure
// reports. Benchmarks import it (`mapstation new --odometry`) and measure how far the back end
// (loops, pose graph, refinement) brings it back to the truth.
//
// Model: every step between consecutive poses gets a small body-frame error exp(xi) whose
// standard deviation grows with the square root of the distance of the step (a random walk in
// heading, tilt and position, so the result does not depend on the pose rate), accumulated
// along the path: D_0 = T_0, D_i = D_(i-1) (T_(i-1)^-1 T_i) exp(xi_i). Heading errors dominate:
// a heading walk of σ rad/√m gives a lateral error growing like σ L^1.5.
#include <cstdint>
#include <string>

#include "mapstation/geometry/trajectory.hpp"

namespace mapstation::simulation {

struct DriftedOdometryOptions {
  std::uint64_t seed = 1;  // the same seed gives the same drift, bit for bit
  // Multiplies every sigma below: 1 gives about 1 m ATE (SE(3)-aligned, RMSE) for a 60..180 s
  // garage drive (60..180 m at 1 m/s): 0.44 m, 1.05 m, 1.72 m at 60, 120, 180 s (means of seeds
  // 1..10, drifted_odometry_test); 0 returns the truth itself.
  double scale = 1.0;
  // Heading (yaw about the body z axis) random walk, rad/√m. The main source of drift of a
  // LiDAR odometry, tuned with scale 1 to the ATE above (about 14 deg over 100 m).
  double heading_per_sqrt_metre = 0.024;
  // Roll and pitch random walk, rad/√m: smaller, a gravity-aligned odometry keeps them better.
  double tilt_per_sqrt_metre = 0.004;
  // Position random walk per axis, m/√m: registration noise and scale error along the path
  // (3 mm per 0.1 m scan step, 10 cm over 100 m).
  double translation_per_sqrt_metre = 0.01;

  std::string validate() const;  // "" when usable
};

// `truth` with the drift above applied (same times, same size; the first pose is kept). Throws
// std::invalid_argument for options that do not validate().
geometry::Trajectory driftedTrajectory(const geometry::Trajectory& truth, const DriftedOdometryOptions& options = {});

}  // namespace mapstation::simulation
