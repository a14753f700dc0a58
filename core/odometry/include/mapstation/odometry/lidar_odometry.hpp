#pragma once
// LiDAR-only odometry in the style of KISS-ICP: per scan, predict the pose with a constant
// velocity, deskew the points with that velocity, register the thinned scan to a local voxel map
// by robust point-to-plane ICP within an adaptive threshold, then add the scan to the map.
// The state (map, trajectory, threshold statistics) lives in this object; feed scans in time order.
#include <Eigen/Core>
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "mapstation/common/run_summary.hpp"
#include "mapstation/geometry/se3.hpp"
#include "mapstation/geometry/trajectory.hpp"
#include "mapstation/odometry/lidar_odometry_options.hpp"
#include "mapstation/odometry/voxel_hash_map.hpp"

namespace mapstation::odometry {

enum class ScanStatus {
  Ok,                     // registered (or the first scan, which defines the map)
  InvalidInput,           // times of the wrong length, non-finite or non-increasing scan time
  TooFewPoints,           // fewer than kMinScanPoints usable points after the range crop
  TooFewCorrespondences,  // the scan does not overlap the map within the threshold
  RegistrationFailed,     // singular or non-finite Gauss-Newton step
};
const char* scanStatusName(ScanStatus status);

// A scan with fewer usable points than this is refused: six unknowns need a real margin.
constexpr std::size_t kMinScanPoints = 10;

struct ScanResult {
  ScanStatus status = ScanStatus::InvalidInput;
  std::string message = "registerScan was not called";
  bool ok() const { return status == ScanStatus::Ok; }
  bool first_scan = false;  // no map existed yet: the pose is the initial pose, nothing was matched

  // T_world_scan at the scan end time. For TooFewPoints / TooFewCorrespondences /
  // RegistrationFailed it is the constant-velocity prediction (the odometry keeps dead reckoning
  // so later scans can register) and must not be used as a measurement; for InvalidInput it is
  // the last accepted pose. The map is only updated by Ok scans.
  geometry::Pose3 pose = geometry::Pose3::Identity();
  double time = 0.0;  // scan end time (seconds)

  std::size_t input_points = 0;
  std::size_t dropped_points = 0;  // non-finite coordinates or time
  std::size_t used_points = 0;     // after the range crop
  std::size_t source_points = 0;   // after thinning: the points ICP registered
  bool deskewed = false;           // per-point times were present and motion compensation ran

  // Of the final ICP (zero for the first scan and for failures).
  std::size_t correspondences = 0;
  std::size_t plane_correspondences = 0;
  int iterations = 0;  // ICP association rounds, summed over the retry and the deskew refinements
  bool converged = false;
  double fitness = 0.0;  // correspondences / source points
  double rmse = 0.0;     // metres
  double threshold = 0.0;  // correspondence distance used (metres)
  // Directions of the pose (of six) that the scan's geometry does not constrain (a corridor's
  // axis, a floor-only view): they keep the motion model's prediction instead of the ICP's
  // drifting estimate. 0 for a well-constrained scan.
  int degenerate_directions = 0;
  double min_eigenvalue_ratio = 1.0;  // smallest / largest eigenvalue of the final J^T W J (scaled)
  // J^T W J of the final ICP over the right perturbation of T_world_scan (x, y, z, rx, ry, rz),
  // and that divided by the residual variance: the information of the edge T_prev^-1 T_this.
  geometry::Matrix6d hessian = geometry::Matrix6d::Zero();
  geometry::Matrix6d information = geometry::Matrix6d::Zero();

  // points[i] moved into the frame of the scan end (a copy of the input when not deskewed);
  // empty when options.return_deskewed_points is false.
  std::vector<Eigen::Vector3d> deskewed_points;

  double milliseconds = 0.0;  // wall time of registerScan
  std::string summary() const;  // one line
  // The shared vocabulary: Ok is Converged (the first scan too) or Stopped (ICP hit its limit),
  // every other status Failed. No iteration budget is given: `iterations` sums the retries.
  common::RunSummary run() const;
};

class LidarOdometry {
 public:
  // Throws std::invalid_argument with options.validate()'s message when the options are unusable.
  explicit LidarOdometry(const LidarOdometryOptions& options = {},
                         const geometry::Pose3& initial_pose = geometry::Pose3::Identity());
  ~LidarOdometry();
  LidarOdometry(LidarOdometry&&) noexcept;
  LidarOdometry& operator=(LidarOdometry&&) noexcept;

  // `points` in the sensor frame; `times` empty or one offset (seconds from the scan start) per
  // point, the scan end being the latest offset; `scan_end_time` strictly increasing (seconds).
  ScanResult registerScan(const std::vector<Eigen::Vector3d>& points, const std::vector<double>& times,
                          double scan_end_time);

  const LidarOdometryOptions& options() const;
  const VoxelHashMap& map() const;
  // The voxel edges in use (the options', or those chosen from the data when they are 0).
  double mapVoxelSize() const;
  double sourceVoxelSize() const;
  // Poses at the scan ends of every scan accepted so far (Ok, or a failure's prediction).
  const geometry::Trajectory& trajectory() const;
  // Body-frame velocity (twist per second) of the constant-velocity model; zero before two poses.
  geometry::Vector6d velocity() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace mapstation::odometry
