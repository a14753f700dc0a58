#include "mapstation/session/odometry_edges.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "mapstation/geometry/rotation.hpp"

namespace mapstation::session {

// Where the defaults come from (RPE = relative pose error over a distance, RMSE, `mapstation eval
// --delta`):
//  - Our odometry step (LIO) on a simulated 120 s garage drive (116 m) against the ground truth:
//    per 0.1 m scan step 3.8 mm and 0.020 deg; over 1 m 6.5 mm (0.65 %) and 0.035 deg; over
//    10 m 1.5 cm (0.15 %) and 0.071 deg; KITTI drift 0.013 %, 0.12 deg per 100 m.
//  - FAST-LIO2 on hku_mb (457 keyframes, 95 m) against SC-PGO's loop-closed poses (built from
//    the same odometry, so a lower bound): over 1 m 1.2 mm, over 10 m 6.9 mm (0.07 %) and
//    0.015 deg; 1.9 cm ATE.
// A chain of N independent edges of d metres accumulates only k d √N = k L / √N, so 1 % per
// edge (the short-span error above) stays well under 1 % over long spans, as measured. Real
// sensors are noisier than the simulator, so the figures are rounded up, not down: the point
// is millimetres to centimetres where a registration's JᵀJ claims 0.5 mm and 0.002 deg per edge
// (information 5e6 and 1e9, measured on a simulated session), so that accepted loops can bend
// the chain. On a drifted 120 s garage drive (0.90 m ATE,
// `simulate --drifted-odometry`) with its 562 true loops accepted, the pose graph brings it to
// 0.16 m with these defaults, 0.25 m with edges claiming 0.3 mm / 0.002 deg.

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
