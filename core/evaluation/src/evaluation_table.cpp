#include <algorithm>
#include <cstdarg>
#include <cstdio>

#include "mapstation/evaluation/evaluation_report.hpp"

namespace mapstation::evaluation {
namespace {

void appendf(std::string& out, const char* format, ...) __attribute__((format(printf, 2, 3)));
void appendf(std::string& out, const char* format, ...) {
  char buffer[512];
  va_list args;
  va_start(args, format);
  const int n = std::vsnprintf(buffer, sizeof buffer, format, args);
  va_end(args);
  if (n > 0) out.append(buffer, std::min(static_cast<std::size_t>(n), sizeof buffer - 1));
}

void appendRow(std::string& out, const std::string& name, const ErrorStatistics& s) {
  appendf(out, "%-28s %10.5f %10.5f %10.5f %10.5f %8zu\n", name.c_str(), s.rmse, s.mean, s.median,
          s.max, s.count);
}

}  // namespace

std::string formatEvaluationTable(const EvaluationResult& r) {
  std::string out;
  appendf(out, "poses        reference %zu, estimate %zu, associated %zu (by %s", r.reference_poses,
          r.estimate_poses, r.associated_pairs, associationMethodName(r.association_method));
  if (r.association_method == AssociationMethod::ByTimestamp) {
    appendf(out, ", max |dt| %.4g s", r.max_time_difference_s);
  }
  out += ")\n";
  appendf(out, "path length  %.3f m (reference)\n", r.reference_path_length_m);
  const Eigen::Vector3d t = r.alignment.transform.translation();
  appendf(out, "alignment    %s: rotation %.4f deg, translation (%.4f, %.4f, %.4f) m, scale %.6f%s\n",
          alignmentModeName(r.alignment.mode),
          geometry::rotationAngle(r.alignment.transform.linear()) * 180.0 / M_PI, t.x(), t.y(), t.z(),
          r.alignment.scale, r.alignment.degenerate ? " (degenerate: positions on a line)" : "");
  out += "\n";
  appendf(out, "%-28s %10s %10s %10s %10s %8s\n", "metric", "rmse", "mean", "median", "max", "count");
  appendRow(out, "ATE translation (m)", r.ate.translation_m);
  appendRow(out, "ATE rotation (deg)", r.ate.rotation_deg);
  char delta[64];
  std::snprintf(delta, sizeof delta, "%g %s", r.rpe.options.delta, deltaUnitName(r.rpe.options.unit));
  if (r.rpe.available()) {
    appendRow(out, std::string("RPE ") + delta + " translation (m)", r.rpe.translation_m);
    appendRow(out, std::string("RPE ") + delta + " rotation (deg)", r.rpe.rotation_deg);
  } else {
    appendf(out, "RPE %s: no pose pair (path shorter than delta)\n", delta);
  }
  out += "\n";
  if (r.kitti.available) {
    appendf(out, "KITTI drift  t_rel %.4f %%, r_rel %.4f deg/100m over %zu segments\n",
            r.kitti.t_rel_pct, r.kitti.r_rel_deg_per_100m, r.kitti.segments.size());
    appendf(out, "  %10s %9s %10s %16s\n", "length (m)", "segments", "t_rel (%)", "r_rel (deg/100m)");
    for (const KittiLengthSummary& s : r.kitti.per_length) {
      appendf(out, "  %10g %9zu %10.4f %16.4f\n", s.length_m, s.segments, s.t_rel_pct,
              s.r_rel_deg_per_100m);
    }
  } else {
    appendf(out, "KITTI drift  n/a: %s\n", r.kitti.message.c_str());
  }
  return out;
}

}  // namespace mapstation::evaluation
