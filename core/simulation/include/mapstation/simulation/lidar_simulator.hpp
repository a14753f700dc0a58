#pragma once
// One LiDAR frame at a time: every ray of the pattern is cast from the sensor pose at the
// ray's own time, and its return is expressed in the sensor frame at that time, so the frame
// carries real motion distortion. Returns get Gaussian range noise and an intensity from the
// surface type; rays that meet nothing within max_range, or a surface nearer than min_range,
// give no point.
#include <cstdint>

#include "mapstation/geometry/point_cloud.hpp"
#include "mapstation/geometry/se3.hpp"
#include "mapstation/simulation/ray_caster.hpp"
#include "mapstation/simulation/scan_pattern.hpp"
#include "mapstation/simulation/trajectory.hpp"

namespace mapstation::simulation {

struct LidarSimulationOptions {
  LidarSpec spec;
  double range_noise_sigma = 0.02;  // metres, std of the range error along the ray
  // The LiDAR pose in the body (IMU) frame: T_imu_lidar.
  geometry::Pose3 imu_from_lidar = geometry::Pose3::Identity();
  // Exact poses are computed at this spacing inside the frame and interpolated (linear
  // position, slerp rotation) for each ray. At 1 ms and walking dynamics the interpolation
  // error is below a micrometre, far under the range noise, at a tiny fraction of the cost.
  double pose_knot_spacing = 1e-3;
  // Point times: false = seconds from the scan start (PCD convention), true = absolute (LAS).
  bool absolute_point_time = false;

  std::string validate() const;
};

struct SimulatedScan {
  geometry::PointCloud cloud;  // points, intensity and time; sensor frame at each point's time
  double t_begin = 0.0, t_end = 0.0;
  std::size_t rays = 0;
  std::size_t too_close = 0;  // surface inside the blind zone
  std::size_t no_return = 0;  // nothing within max_range
};

// Livox-like intensity: the surface reflectivity, dimmed at grazing incidence
// (0.4 + 0.6 cos), rounded to an integer in [0, 255].
float intensityFor(double reflectivity, double cos_incidence);

class LidarSimulator {
 public:
  // Keeps references: `caster` (and its world) and `trajectory` must outlive the simulator.
  LidarSimulator(const RayCaster& caster, const SimulatedTrajectory& trajectory, LidarSimulationOptions options);

  // Scan `index` covers [index * period, (index + 1) * period). Its noise comes from a stream
  // seeded by (seed, index), so scans can be simulated in any order or in parallel.
  SimulatedScan scan(std::size_t index, std::uint64_t seed) const;

  // T_world_lidar(t), exact.
  geometry::Pose3 worldFromLidar(double t) const;
  const LidarSimulationOptions& options() const { return options_; }

 private:
  const RayCaster& caster_;
  const SimulatedTrajectory& trajectory_;
  LidarSimulationOptions options_;
};

}  // namespace mapstation::simulation
