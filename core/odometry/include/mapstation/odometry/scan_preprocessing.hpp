#pragma once
// The per-scan preparation steps of the odometry, as free functions on plain types: range crop
// (returning indices, so the caller keeps per-point fields aligned) and motion compensation
// (deskew) with a constant body-frame velocity. Voxel thinning is geometry::voxelFirstPoints.
#include <Eigen/Core>
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "mapstation/geometry/se3.hpp"

namespace mapstation::odometry {

// Indices of the points with finite coordinates (and a finite time when `times` is not empty)
// whose distance from the sensor origin lies in [min_range, max_range].
std::vector<std::size_t> selectInRange(const std::vector<Eigen::Vector3d>& points, const std::vector<double>& times,
                                       double min_range, double max_range);

// Points with a non-finite coordinate (or a non-finite time when `times` is not empty).
std::size_t countUnusablePoints(const std::vector<Eigen::Vector3d>& points, const std::vector<double>& times);

// Earliest and latest finite time; false (both 0) when there is none.
bool finiteTimeSpan(const std::vector<double>& times, double& first, double& last);

// The checks every odometry makes before a scan: a finite end time, one time per point (or none),
// and an end time after `previous_end` (when there is a previous scan). Empty when all hold, else
// the problem in a sentence.
std::string checkScanInput(const std::vector<Eigen::Vector3d>& points, const std::vector<double>& times,
                           double scan_end_time, const double* previous_end);

// Motion compensation. With a constant body-frame velocity v (a twist per second, (rho, phi) as
// in geometry::se3Exp) the sensor pose at time t is T(t) = T_end * exp((t - t_end) v), so a point
// p_i measured at t_i is p_i' = exp((t_i - t_end) v) * p_i in the frame of the scan end.
// `times` are offsets from the scan start; the scan end is the latest of them.
class ScanDeskewer {
 public:
  // `times` (same length as the points to correct) must outlive the deskewer.
  ScanDeskewer(const std::vector<double>& times, const geometry::Vector6d& velocity);
  // Any motion: `end_from_offset(t)` is the sensor pose at offset t seen from the sensor at the
  // scan end (T_end^-1 T(t)); the LiDAR-inertial odometry passes its IMU-propagated poses.
  ScanDeskewer(const std::vector<double>& times, const std::function<geometry::Pose3(double)>& end_from_offset);
  // Point `i` of the scan, moved into the frame of the scan end.
  Eigen::Vector3d operator()(const Eigen::Vector3d& point, std::size_t i) const;

 private:
  void tabulate(const std::function<geometry::Pose3(double)>& end_from_offset);
  // exp((t - t_end) v) (or end_from_offset(t)) tabulated over [t_first, t_end] in kSteps steps, nearest entry used. For a
  // 0.1 s sweep one step is 0.1 ms, i.e. 1 mm at 10 m/s: far below the LiDAR noise, for a cost
  // of kSteps exponentials instead of one per point.
  static constexpr int kSteps = 1024;
  const std::vector<double>& times_;
  double t_first_ = 0.0, t_end_ = 0.0, steps_per_second_ = 0.0;
  std::vector<geometry::Pose3> table_;
};

// Deskews `points[i]` for each i in `indices` (or every point when `indices` is null).
std::vector<Eigen::Vector3d> deskewPoints(const std::vector<Eigen::Vector3d>& points, const std::vector<double>& times,
                                          const geometry::Vector6d& velocity,
                                          const std::vector<std::size_t>* indices = nullptr);

}  // namespace mapstation::odometry
