#include "mapstation/session/odometry_edges.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "mapstation/geometry/rotation.hpp"

namespace mapstation::session {

// Where the defaults come from (measured on this machine, see the README's "Measured figures"):
//  - FAST-LIO2 on hku_mb (457 Livox keyframes, shared/data): its odometry against the loop-closed
//    optimized poses drifts by about 1 % of the distance (KITTI-style segments).
//  - Our odometry step on a simulated 60 s garage drive against the ground truth: a fraction of
//    a percent per metre and hundredths of a degree per metre.
// 1 % and 0.0002 rad/m are the honest round figures for typical LiDAR odometry; a registration's
// JᵀJ would claim sub-millimetre edges instead.

std::string OdometryDriftModel::validate() const {
  const auto bad = [](double v) { return !std::isfinite(v) || v < 0.0; };
  if (bad(translation_per_metre)) return "drift translation_per_metre must be a finite number >= 0";
  if (bad(rotation_per_metre)) return "drift rotation_per_metre must be a finite number >= 0";
  if (bad(rotation_per_radian)) return "drift rotation_per_radian must be a finite number >= 0";
  if (bad(translation_floor) || translation_floor == 0.0) {
    return "drift translation_floor must be a finite number > 0 (a standing robot is not infinitely certain)";
  }
  if (bad(rotation_floor) || rotation_floor == 0.0) {
    return "drift rotation_floor must be a finite number > 0 (a standing robot is not infinitely certain)";
  }
  return "";
}

std::string OdometryDriftModel::summary() const {
  constexpr double kDeg = 180.0 / M_PI;
  char text[200];
  std::snprintf(text, sizeof text, "%.3g %%/m, %.3g deg/m, %.3g %%/rad, floors %.3g mm, %.3g deg",
                100.0 * translation_per_metre, rotation_per_metre * kDeg, 100.0 * rotation_per_radian,
                1000.0 * translation_floor, rotation_floor * kDeg);
  return text;
}

Matrix6d odometryInformation(const Pose3& relative, const OdometryDriftModel& model) {
  if (const std::string problem = model.validate(); !problem.empty()) throw std::invalid_argument(problem);
  const double d = relative.translation().norm();
  const double theta = geometry::rodriguesFromRotation(relative.linear()).norm();
  const auto square = [](double v) { return v * v; };
  const double var_t = square(model.translation_floor) + square(model.translation_per_metre * d);
  const double var_r = square(model.rotation_floor) + square(model.rotation_per_metre * d) +
                       square(model.rotation_per_radian * theta);
  Matrix6d info = Matrix6d::Zero();
  info.diagonal() << 1.0 / var_t, 1.0 / var_t, 1.0 / var_t, 1.0 / var_r, 1.0 / var_r, 1.0 / var_r;
  return info;
}

std::vector<PoseGraphEdge> odometryEdgeChain(const Session& session, PoseSet set, const OdometryDriftModel& model) {
  if (const std::string problem = model.validate(); !problem.empty()) throw std::invalid_argument(problem);
  std::vector<PoseGraphEdge> edges;
  for (std::size_t i = 1; i < session.scans.size(); ++i) {
    const Scan& a = session.scans[i - 1];
    const Scan& b = session.scans[i];
    if (!a.pose(set) || !b.pose(set)) continue;
    PoseGraphEdge edge;
    edge.from = a.id;
    edge.to = b.id;
    edge.measurement = geometry::relativePose(*a.pose(set), *b.pose(set));
    edge.information = odometryInformation(edge.measurement, model);
    edge.kind = "odometry";
    edges.push_back(edge);
  }
  return edges;
}

}  // namespace mapstation::session
