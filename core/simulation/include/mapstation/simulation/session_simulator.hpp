#pragma once
// `mapstation simulate`: a complete simulated mapping session with ground truth.
//
// Output folder:
//   session.json                  scans (file, t_begin, t_end, sensor_id), imu file, settings:
//                                 sensor model, extrinsic, scenario, seed. No pose of any kind.
//   scans/scan_NNNNNN.pcd|.las    one 0.1 s frame each, sensor frame, per-point time
//                                 (PCD: seconds from t_begin; LAS: absolute gps_time)
//   imu.csv                       HDMapping IMU CSV at the IMU rate (unless no IMU)
//   ground_truth/trajectory.tum   T_world_lidar at every IMU sample time
//   ground_truth/scan_poses.tum   T_world_lidar at each scan's t_end (what odometry reports)
//   ground_truth/drifted_odometry.tum  with write_drifted_odometry: scan_poses.tum made to drift
//                                 (driftedTrajectory), an odometry to import with
//                                 `mapstation new --odometry`; not ground truth
//   ground_truth/README.txt       the conventions above, for whoever scores a run
// The same options and seed give bit-identical files whatever the thread count.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>

#include "mapstation/common/progress.hpp"
#include "mapstation/simulation/scan_pattern.hpp"
#include "mapstation/simulation/trajectory.hpp"

namespace mapstation::simulation {

enum class ScanFileFormat { Pcd, Las };

struct SimulationOptions {
  std::filesystem::path output_dir;
  std::string scenario = "garage";   // a name under <assets>/scenarios, or a path to a .json
  std::filesystem::path assets_dir;  // empty: findAssetsDir() (MAPSTATION_ASSETS, source tree)
  double duration = 60.0;            // seconds; scans cover [0, duration)
  LidarModel sensor = LidarModel::Avia;
  double imu_rate = 200.0;  // Hz; also the rate of ground_truth/trajectory.tum
  std::uint64_t seed = 1;
  bool write_imu = true;  // false: no imu.csv and no imu_file in the session
  ScanFileFormat format = ScanFileFormat::Pcd;
  int threads = 0;         // worker threads for the scans; 0 = all cores
  bool overwrite = false;  // replace a session already in output_dir (stale scans are removed)
  // Also write ground_truth/drifted_odometry.tum, seeded with `seed`; drift_scale multiplies the
  // drift (1: about 1 m ATE for a 60..180 s drive, see DriftedOdometryOptions).
  bool write_drifted_odometry = false;
  double drift_scale = 1.0;

  std::string validate() const;  // empty when valid
};

struct SimulationResult {
  std::string scenario;
  std::string sensor;
  std::size_t scans = 0;
  std::size_t rays = 0;
  std::size_t points = 0;
  std::size_t imu_samples = 0;
  double path_length = 0.0;        // one lap, metres
  double min_clearance = 0.0;      // closest approach of the path to the world, metres
  TrajectoryLimits limits;         // over the whole session
  double seconds_setup = 0.0;      // loading, BVH, checks
  double seconds_scans = 0.0;      // ray casting and writing the scans
  double seconds_total = 0.0;
  int threads_used = 0;
  std::uint64_t output_bytes = 0;  // everything written under output_dir
  std::string drifted_odometry;    // relative path of the drifted odometry, "" when not written

  std::string summary() const;  // one line
};

// `progress` (optional) gets a report as scans complete ("scan 12/400"), from worker threads,
// one call at a time. A cancel is noticed before each scan and throws common::Cancelled; the
// scans written so far stay, but no session.json is written, so the folder is no session.
// Throws std::invalid_argument for invalid options and io::IoError for file problems (an
// unknown scenario, a bad asset, an output folder that already holds a session).
SimulationResult simulateSession(const SimulationOptions& options, common::Progress* progress = nullptr);

}  // namespace mapstation::simulation
