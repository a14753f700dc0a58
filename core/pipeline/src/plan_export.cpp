#include "mapstation/pipeline/plan_export.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <vector>

#include "mapstation/io/atomic_file.hpp"
#include "mapstation/io/error.hpp"
#include "mapstation/planning/plan_output.hpp"
#include "mapstation/planning/time_model.hpp"
#include "mapstation/session/plan_csv.hpp"
#include "mapstation/session/session_parts.hpp"

namespace mapstation::pipeline {
namespace {

namespace fs = std::filesystem;

const session::PlanData& requirePlan(const session::Session& session, std::shared_ptr<const session::PlanData>& keep) {
  if (session.plan.empty()) throw ExportError("the session has no plan yet (run the plan step)");
  keep = session::planOf(session);
  if (!keep) throw ExportError("the session has no plan yet (run the plan step)");
  return *keep;
}

double option(const nlohmann::json& j, const char* key, double fallback) {
  const auto it = j.find(key);
  return it != j.end() && it->is_number() ? it->get<double>() : fallback;
}

// The limits the plan was made with: the report's options, else the session's plan settings
// (the plan step merges those over the defaults), else the defaults. Older reports say vmax/amax.
planning::KinematicLimits planLimits(const session::Session& session, const nlohmann::json& report) {
  const planning::CoveragePlanOptions defaults;
  planning::KinematicLimits limits = defaults.limits;
  const auto settings = session.settings.find("plan");
  const nlohmann::json from = report.is_object() && report.contains("options") ? report["options"]
                              : settings != session.settings.end()             ? *settings
                                                                               : nlohmann::json::object();
  limits.v_max = option(from, "v_max", option(from, "vmax", limits.v_max));
  limits.a_max = option(from, "a_max", option(from, "amax", limits.a_max));
  limits.sharp_turn_deg = option(from, "sharp_turn_deg", limits.sharp_turn_deg);
  if (!limits.validate().empty()) throw ExportError("the plan's kinematic limits are invalid: " + limits.validate());
  return limits;
}

}  // namespace

planning::CoveragePlan storedPlan(const session::Session& session, std::vector<std::string>* warnings) {
  std::shared_ptr<const session::PlanData> keep;
  const session::PlanData& data = requirePlan(session, keep);
  const fs::path csv = session.resolve(session.plan);
  planning::CoveragePlan plan;
  session::PlanCsvRows rows = session::parsePlanCsv(data.csv, csv);
  if (!rows.xy.empty() && rows.t.empty()) throw io::IoError(csv, "", "the header names no t column (the times the speeds are solved from)");
  plan.path = std::move(rows.xy);
  plan.t = std::move(rows.t);
  if (plan.path.empty()) throw ExportError(csv.string() + ": the plan has no path");
  const planning::KinematicLimits limits = planLimits(session, data.report);
  // The session keeps no speeds: they are solved from the stored times, segment by segment from
  // rest, as the exit speed for which the model's profile takes the segment's stored time
  // (segmentTime falls as the exit speed rises). Not the model re-run on the stored path: the CSV
  // rounds positions to 0.1 mm, which turns sub-millimetre segments past the sharp-turn angle and
  // moves full stops (on the demo plan 99 of 911 speeds then differ, by up to 1 m/s). A segment no
  // exit speed times within rounding is counted in a warning (its exit speed is the nearest).
  plan.speed.assign(plan.path.size(), 0.0);
  std::size_t off = 0, segments = 0, first_off = 0;
  for (std::size_t k = 0; k + 1 < plan.path.size(); ++k) {
    const double length = (plan.path[k + 1] - plan.path[k]).norm();
    const double v0 = plan.speed[k], dt = plan.t[k + 1] - plan.t[k];
    if (length <= 1e-9) {
      plan.speed[k + 1] = v0;
      continue;
    }
    ++segments;
    double lo = 0.0, hi = std::min(limits.v_max, std::sqrt(v0 * v0 + 2.0 * limits.a_max * length));
    for (int i = 0; i < 60; ++i) {
      const double mid = 0.5 * (lo + hi);
      (planning::segmentTime(length, v0, mid, limits) > dt ? lo : hi) = mid;
    }
    plan.speed[k + 1] = 0.5 * (lo + hi);
    if (std::abs(planning::segmentTime(length, v0, plan.speed[k + 1], limits) - dt) > 3e-3 + 1e-3 * dt && off++ == 0) {
      first_off = k + 1;
    }
  }
  if (!plan.speed.empty()) plan.speed.back() = 0.0;
  if (off > 0 && warnings) {
    char text[320];
    std::snprintf(text, sizeof text,
                  "%zu of %zu segments (the first to vertex %zu) take a time the time model (v_max %g m/s, a_max %g m/s²)"
                  " does not give; their exit speeds are the nearest it allows",
                  off, segments, first_off, limits.v_max, limits.a_max);
    warnings->push_back(csv.string() + ": " + text);
  }
  plan.speed.back() = 0.0;
  return plan;
}

FileExportReport exportPlanReport(const session::Session& session, const fs::path& output_json) {
  std::shared_ptr<const session::PlanData> keep;
  const session::PlanData& data = requirePlan(session, keep);
  if (data.report.is_null()) throw ExportError("the session's plan has no report (" + session.plan + " has no .json beside it)");
  io::writeFileAtomically(output_json, data.report.dump(2) + "\n");
  return {{output_json}};
}

FileExportReport exportPlanImage(const session::Session& session, const fs::path& output_png) {
  if (session.grid_map.empty()) throw ExportError("the session has no grid map yet (run the flatten step)");
  std::shared_ptr<const session::PlanData> keep;
  const session::PlanData& data = requirePlan(session, keep);
  const auto layers = session::gridOf(session);
  planning::CoveragePlan plan;
  // Only the path: the picture needs no times (so any plan CSV draws, timed by the model or not).
  plan.path = session::parsePlanCsv(data.csv, session.resolve(session.plan)).xy;
  const geometry::OccupancyGrid& grid = layers->grid;
  plan.width = grid.width;
  plan.height = grid.height;
  plan.resolution = grid.resolution;
  plan.origin_x = grid.origin_x;
  plan.origin_y = grid.origin_y;
  plan.origin_yaw = grid.origin_yaw;
  const bool mask_fits = layers->nogo.width == grid.width && layers->nogo.height == grid.height;
  planning::writePlanImage(output_png, grid, mask_fits ? layers->nogo.nogo : std::vector<std::uint8_t>(), plan);
  return {{output_png}};
}

FileExportReport exportRobotPath(const session::Session& session, const fs::path& output,
                                 std::vector<std::string>* warnings) {
  const std::string ext = output.extension().string();
  if (ext != ".yaml" && ext != ".yml" && ext != ".csv") {
    throw ExportError(output.string() + ": the robot path is written as .yaml, .yml or .csv");
  }
  const planning::CoveragePlan plan = storedPlan(session, warnings);
  io::writeFileAtomically(output, ext == ".csv" ? planning::planRobotPathCsv(plan) : planning::planRobotPathYaml(plan));
  return {{output}};
}

}  // namespace mapstation::pipeline
