#include "mapstation/odometry/scan_preprocessing.hpp"

#include <algorithm>
#include <cmath>


namespace mapstation::odometry {

std::vector<std::size_t> selectInRange(const std::vector<Eigen::Vector3d>& points, const std::vector<double>& times,
                                       double min_range, double max_range) {
  const bool check_time = !times.empty();
  const double min2 = min_range * min_range, max2 = max_range * max_range;
  std::vector<std::size_t> kept;
  kept.reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3d& p = points[i];
    if (!p.allFinite() || (check_time && !std::isfinite(times[i]))) continue;
    const double r2 = p.squaredNorm();
    if (r2 >= min2 && r2 <= max2) kept.push_back(i);
  }
  return kept;
}

std::size_t countUnusablePoints(const std::vector<Eigen::Vector3d>& points, const std::vector<double>& times) {
  std::size_t bad = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    bad += !points[i].allFinite() || (!times.empty() && !std::isfinite(times[i]));
  }
  return bad;
}

bool finiteTimeSpan(const std::vector<double>& times, double& first, double& last) {
  first = last = 0.0;
  bool any = false;
  for (double t : times) {
    if (!std::isfinite(t)) continue;
    first = any ? std::min(first, t) : t;
    last = any ? std::max(last, t) : t;
    any = true;
  }
  return any;
}

std::string checkScanInput(const std::vector<Eigen::Vector3d>& points, const std::vector<double>& times,
                           double scan_end_time, const double* previous_end) {
  if (!std::isfinite(scan_end_time)) return "scan end time is not finite";
  if (!times.empty() && times.size() != points.size()) {
    return std::to_string(times.size()) + " per-point times for " + std::to_string(points.size()) + " points";
  }
  if (previous_end && !(scan_end_time > *previous_end)) {
    return "scan end time does not increase (previous scan ended later)";
  }
  return {};
}

ScanDeskewer::ScanDeskewer(const std::vector<double>& times, const geometry::Vector6d& velocity) : times_(times) {
  tabulate([&](double t) { return geometry::se3Exp((t - t_end_) * velocity); });
}

ScanDeskewer::ScanDeskewer(const std::vector<double>& times, const std::function<geometry::Pose3(double)>& end_from_offset)
    : times_(times) {
  tabulate(end_from_offset);
}

void ScanDeskewer::tabulate(const std::function<geometry::Pose3(double)>& end_from_offset) {
  double first = 0.0, last = 0.0;
  finiteTimeSpan(times_, first, last);
  t_first_ = first;
  t_end_ = last;
  const double span = last - first;
  steps_per_second_ = span > 0.0 ? kSteps / span : 0.0;
  table_.resize(kSteps + 1);
  for (int s = 0; s <= kSteps; ++s) {
    const double t = span > 0.0 ? first + span * s / kSteps : last;
    table_[static_cast<std::size_t>(s)] = end_from_offset(t);
  }
}

Eigen::Vector3d ScanDeskewer::operator()(const Eigen::Vector3d& point, std::size_t i) const {
  if (i >= times_.size() || !std::isfinite(times_[i])) return point;
  const double t = times_[i];
  const double step = std::round((t - t_first_) * steps_per_second_);
  const auto s = static_cast<std::size_t>(std::clamp(step, 0.0, static_cast<double>(kSteps)));
  return table_[s] * point;
}

std::vector<Eigen::Vector3d> deskewPoints(const std::vector<Eigen::Vector3d>& points, const std::vector<double>& times,
                                          const geometry::Vector6d& velocity, const std::vector<std::size_t>* indices) {
  const ScanDeskewer deskew(times, velocity);
  std::vector<Eigen::Vector3d> out;
  if (indices) {
    out.reserve(indices->size());
    for (std::size_t i : *indices) out.push_back(deskew(points[i], i));
  } else {
    out.reserve(points.size());
    for (std::size_t i = 0; i < points.size(); ++i) out.push_back(deskew(points[i], i));
  }
  return out;
}

}  // namespace mapstation::odometry
