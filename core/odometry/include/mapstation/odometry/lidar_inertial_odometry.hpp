#pragma once
// LiDAR-inertial odometry in the style of FAST-LIO (Xu & Zhang, RA-L 2021; FAST-LIO2, T-RO 2022):
// per scan, the IMU propagates the state and its covariance from the previous scan end to this
// one (forward propagation); the propagated poses undistort every point to the scan end with its
// own time (backward propagation); an iterated error-state Kalman update then matches the thinned
// points to planes fitted to the k nearest map points; finally the undistorted points enter the
// bounded voxel map at the updated pose.
// Feed IMU samples (addImu) at least up to a scan's end before registering that scan.
#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "mapstation/geometry/se3.hpp"
#include "mapstation/geometry/trajectory.hpp"
#include "mapstation/odometry/imu_initializer.hpp"
#include "mapstation/odometry/imu_propagation.hpp"
#include "mapstation/odometry/lidar_odometry.hpp"
#include "mapstation/odometry/lio_options.hpp"
#include "mapstation/odometry/voxel_hash_map.hpp"

namespace mapstation::odometry {

// A scan's result as in the LiDAR-only mode (pose = T_world_lidar at the scan end, information of
// the edge from the previous scan, ...) plus the inertial state. `iterations` counts the updates'
// Gauss-Newton iterations; `threshold` is the correspondence gate.
struct LioScanResult : ScanResult {
  ImuState state;  // after the update (the prediction when the scan failed)
  int imu_samples = 0;         // IMU samples inside the propagation interval
  double longest_imu_gap = 0.0;  // longest interval without an IMU sample in it (seconds)
  bool imu_gap = false;        // longest_imu_gap > options.max_imu_gap, or IMU missing at the end
  std::string warning;         // empty, or what was wrong with the input of this scan
};

class LidarInertialOdometry {
 public:
  // `initial_pose`: T_world_lidar at the end of the first scan. Throws std::invalid_argument when
  // the options are unusable.
  explicit LidarInertialOdometry(const LioOptions& options = {},
                                 const geometry::Pose3& initial_pose = geometry::Pose3::Identity());
  ~LidarInertialOdometry();
  LidarInertialOdometry(LidarInertialOdometry&&) noexcept;
  LidarInertialOdometry& operator=(LidarInertialOdometry&&) noexcept;

  // Appends samples (SI units, IMU frame). Throws std::invalid_argument naming the sample when a
  // time is not finite or goes backwards, or a value is not finite: the filter never silently
  // integrates a reordered stream.
  void addImu(const geometry::ImuSample& sample);
  void addImu(const geometry::ImuStream& samples);

  // `points` in the LiDAR frame; `times` empty (no undistortion, said in the warning) or one
  // offset per point (seconds from the scan start, the latest being the scan end);
  // `scan_end_time` strictly increasing, on the IMU's clock. The first scan initializes the filter
  // from the first IMU samples (options.init) and starts the map.
  LioScanResult registerScan(const std::vector<Eigen::Vector3d>& points, const std::vector<double>& times,
                             double scan_end_time);

  const LioOptions& options() const;
  const VoxelHashMap& map() const;
  bool initialized() const;
  const ImuInitialization& initialization() const;  // of the first scan
  const ImuState& state() const;
  const StateCovariance& covariance() const;
  // T_world_lidar at every scan end registered so far.
  const geometry::Trajectory& trajectory() const;
  // T_world_lidar at every IMU sample time between the first and the last scan end, the
  // propagated poses with each scan's correction spread linearly over its interval.
  const geometry::Trajectory& imuRateTrajectory() const;
  // IMU samples held for the coming scans (those older than about a second before the last scan
  // end, registered or failed, are dropped in batches of more than 1000).
  std::size_t bufferedImuSamples() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace mapstation::odometry
