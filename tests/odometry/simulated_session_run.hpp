#pragma once
// Shared by the simulated-session tests and odometry_bench: runs the LiDAR-inertial or the
// LiDAR-only odometry over a session written by `mapstation simulate` (scans read one at a time,
// as the pipeline step does) and scores it against the session's ground_truth/scan_poses.tum.
// It differs from the shipped `odometry` step in one thing only: it starts the filter at the true
// first pose, where the step starts at the session's first initial pose (identity for a simulated
// session). Same code, same options; the ATE still differs (garage Avia + IMU, 60 s, seed 1: 0.77
// cm here, 2.05 cm for the step) because the simulated garage's walls lie on the world axes at
// round coordinates, so only in the true frame do the map's voxel grids fall in phase with them
// (5 cm off the true pose: 1.51 cm). The step's figure is the one a real building gives; it is
// measured by scripts/bench_tools/odometry_step_bench.sh.
#include <filesystem>
#include <string>
#include <vector>

#include "mapstation/geometry/trajectory.hpp"
#include "mapstation/odometry/lidar_odometry_options.hpp"
#include "mapstation/odometry/lio_options.hpp"

namespace mapstation::test {

enum class OdometryMode { Lio, LidarOnly };

struct SessionRun {
  geometry::Trajectory estimate;  // T_world_lidar per scan, started at the first true pose
  geometry::Trajectory imu_rate;  // LIO only
  std::vector<double> milliseconds, cpu_milliseconds;  // per scan, registration only
  int failures = 0;
  int imu_gap_scans = 0;
  std::string first_problem;  // the first failure or warning, for messages
  std::size_t scans = 0;
  double sensor_seconds = 0.0;  // time the scans span
  double path_length_m = 0.0;   // of the ground truth
  // Translation ATE after a rigid fit of the positions (evo_ape -a), and its maximum.
  double ate_rmse_m = 0.0, ate_max_m = 0.0, rotation_rmse_deg = 0.0;
  // |end position error| with both started at the same pose, in % of the path length.
  double end_drift_percent = 0.0;
  // ATE of the IMU-rate trajectory against ground_truth/trajectory.tum (LIO only).
  double imu_rate_ate_rmse_m = 0.0;
  double peak_rss_mib = 0.0;  // high-water mark of the process during the run
  // |t_estimate - t_truth| per scan, both started at the same pose (for tracing divergence).
  std::vector<double> position_errors_m;
  std::vector<std::string> scan_summaries;
};

// `lidar` holds the preprocessing/map settings of both modes (LioOptions::fromLidarOptions); for
// the LIO `lio_overrides(lio)` may change the rest. The extrinsic comes from the session settings.
SessionRun runOdometryOnSession(const std::filesystem::path& session_folder, OdometryMode mode,
                                const odometry::LidarOdometryOptions& lidar,
                                void (*lio_overrides)(odometry::LioOptions&) = nullptr);

// Peak resident memory since the last reset (VmHWM of /proc/self/status), MiB; the reset asks the
// kernel to restart the high-water mark (writing 5 to /proc/self/clear_refs).
void resetPeakRss();
double peakRssMib();

}  // namespace mapstation::test
