#pragma once
// Shared by the real keyframe tests and benchmarks: a folder of keyframes as SLAM systems export
// them (Scans/000000.pcd ..., times.txt with one time per scan, KITTI pose files such as
// odom_poses.txt / optimized_poses.txt), e.g. shared/data/lidar/hku_mb_keyframes. Runs our
// LiDAR-only odometry over it, and the naive baseline a user would write first (scan-to-scan
// point-to-plane ICP from a constant-velocity guess), and scores both against a reference.
#include <filesystem>
#include <string>
#include <vector>

#include "mapstation/geometry/point_cloud.hpp"
#include "mapstation/geometry/trajectory.hpp"
#include "mapstation/odometry/lidar_odometry.hpp"

namespace mapstation::test {

struct KeyframeSequence {
  std::vector<geometry::PointCloud> scans;  // sensor frame, in file-name order
  std::vector<double> times;                // seconds, one per scan
  geometry::Trajectory reference;           // the reference poses, stamped with `times`
};

// Loads folder/Scans/*.pcd (sorted by name), folder/times.txt and folder/`reference_file` (KITTI);
// throws io::IoError when the counts differ or a file is bad.
KeyframeSequence loadKeyframeSequence(const std::filesystem::path& folder, const std::string& reference_file);

struct KeyframeRun {
  geometry::Trajectory estimate;
  std::vector<double> milliseconds;      // wall time per scan
  std::vector<double> cpu_milliseconds;  // process CPU time per scan
  int failures = 0, degenerate = 0;
  double ate_se3_rmse_m = 0.0, ate_se3_max_m = 0.0, rotation_rmse_deg = 0.0;
  // Consecutive steps whose relative motion is off the reference's by > 0.2 m or > 3 degrees.
  int bad_steps = 0;
  double map_voxel = 0.0, source_voxel = 0.0;  // in use at the end (our odometry only)
  std::vector<std::string> summaries;  // per scan (our odometry only)
};

// Scores `estimate` (one pose per scan) against data.reference: SE(3)-aligned ATE, bad steps.
void scoreKeyframeRun(const KeyframeSequence& data, KeyframeRun& run);

// Our odometry from the identity, scan end times = data.times (as the pipeline step does).
KeyframeRun runOdometryOnKeyframes(const KeyframeSequence& data, const odometry::LidarOdometryOptions& options);

// The naive baseline: each scan registered onto the previous one by point-to-plane ICP on
// `voxel` downsampled clouds, from a constant-velocity guess.
KeyframeRun runScanToScanIcp(const KeyframeSequence& data, double voxel);

}  // namespace mapstation::test
