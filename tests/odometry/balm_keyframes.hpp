#pragma once
// Shared by the BALM test and benchmark: the 30 real keyframes of shared/data/lidar/
// balm_realworld_30_59 (full30.pcd ... full59.pcd, 0.5 s apart, already deskewed) with their LIO
// poses from alidarPose.csv, an odometry run over them, and its ATE against those poses.
#include <filesystem>
#include <vector>

#include "mapstation/geometry/point_cloud.hpp"
#include "mapstation/geometry/trajectory.hpp"
#include "mapstation/odometry/lidar_odometry.hpp"

namespace mapstation::test {

struct BalmKeyframes {
  std::vector<int> indices;                    // k of full{k}.pcd, ascending
  std::vector<geometry::PointCloud> scans;     // sensor frame
  geometry::Trajectory reference;              // pose k of alidarPose.csv for each scan
};

// Loads every full{k}.pcd of the folder and its reference pose; throws io::IoError on bad files.
BalmKeyframes loadBalmKeyframes(const std::filesystem::path& folder);

struct BalmRun {
  geometry::Trajectory estimate;  // one pose per scan (failures keep their prediction)
  std::vector<double> milliseconds;      // wall time of registerScan
  std::vector<double> cpu_milliseconds;  // process CPU time of registerScan (all threads)
  int failures = 0;
  std::size_t mean_source_points = 0;
  // Translation ATE: started at the first reference pose and compared as is ("none"), and after
  // a rigid Umeyama fit of the positions ("se3", evo_ape -a).
  double ate_rmse_m = 0.0, ate_max_m = 0.0;
  double ate_se3_rmse_m = 0.0;
  double rotation_rmse_deg = 0.0;
};

// Runs the odometry from the first reference pose; scan end times are the reference stamps.
BalmRun runOdometryOnBalm(const BalmKeyframes& data, const odometry::LidarOdometryOptions& options);

}  // namespace mapstation::test
