#include "mapstation/pipeline/plan_export.hpp"

#include <cmath>
#include <cstdlib>
#include <sstream>
#include <vector>

#include "mapstation/io/atomic_file.hpp"
#include "mapstation/io/error.hpp"
#include "mapstation/planning/plan_output.hpp"
#include "mapstation/planning/time_model.hpp"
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

std::vector<std::string> cells(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) {
    const auto b = cell.find_first_not_of(" \t\r");
    const auto e = cell.find_last_not_of(" \t\r");
    out.push_back(b == std::string::npos ? std::string() : cell.substr(b, e - b + 1));
  }
  return out;
}

bool number(const std::string& text, double& value) {
  if (text.empty()) return false;
  char* end = nullptr;
  value = std::strtod(text.c_str(), &end);
  return end == text.c_str() + text.size() && std::isfinite(value);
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

planning::CoveragePlan storedPlan(const session::Session& session) {
  std::shared_ptr<const session::PlanData> keep;
  const session::PlanData& data = requirePlan(session, keep);
  const fs::path csv = session.resolve(session.plan);
  planning::CoveragePlan plan;
  std::istringstream in(data.csv);
  std::string line;
  int cx = -1, cy = -1, ct = -1, number_of_line = 0;
  while (std::getline(in, line)) {
    ++number_of_line;
    if (line.find_first_not_of(" \t\r") == std::string::npos || line[0] == '#') continue;
    const auto row = cells(line);
    if (cx < 0) {
      for (int i = 0; i < static_cast<int>(row.size()); ++i) {
        if (row[i] == "x") cx = i;
        if (row[i] == "y") cy = i;
        if (row[i] == "t") ct = i;
      }
      if (cx < 0 || cy < 0 || ct < 0) throw io::IoError(csv, "line " + std::to_string(number_of_line), "the header names no x, y and t columns");
      continue;
    }
    double x = 0, y = 0, t = 0;
    const int last = std::max(cx, std::max(cy, ct));
    if (last >= static_cast<int>(row.size()) || !number(row[cx], x) || !number(row[cy], y) || !number(row[ct], t)) {
      throw io::IoError(csv, "line " + std::to_string(number_of_line), "expected numeric x, y, t columns");
    }
    plan.path.emplace_back(x, y);
    plan.t.push_back(t);
  }
  if (plan.path.empty()) throw ExportError(csv.string() + ": the plan has no path");
  const planning::KinematicLimits limits = planLimits(session, data.report);
  const planning::PathTiming timing = planning::timePath(plan.path, limits);
  // The CSV keeps times to the millisecond; anything further off is another model's timing, whose
  // speeds the time model would not give.
  for (std::size_t i = 0; i < plan.t.size(); ++i) {
    if (std::abs(timing.t[i] - plan.t[i]) > 2e-3) {
      char text[256];
      std::snprintf(text, sizeof text,
                    ": the time at vertex %zu (%.3f s) is not the time model's (%.3f s with v_max %g m/s, a_max %g m/s²);"
                    " run the plan step again",
                    i, plan.t[i], timing.t[i], limits.v_max, limits.a_max);
      throw ExportError(csv.string() + text);
    }
  }
  plan.speed = timing.v;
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
  std::istringstream in(data.csv);
  std::string line;
  int cx = -1, cy = -1;
  while (std::getline(in, line)) {
    if (line.find_first_not_of(" \t\r") == std::string::npos || line[0] == '#') continue;
    const auto row = cells(line);
    if (cx < 0) {
      for (int i = 0; i < static_cast<int>(row.size()); ++i) {
        if (row[i] == "x") cx = i;
        if (row[i] == "y") cy = i;
      }
      if (cx < 0 || cy < 0) throw io::IoError(session.resolve(session.plan), "", "the header names no x and y columns");
      continue;
    }
    double x = 0, y = 0;
    if (std::max(cx, cy) >= static_cast<int>(row.size()) || !number(row[cx], x) || !number(row[cy], y)) {
      throw io::IoError(session.resolve(session.plan), "", "expected numeric x, y columns");
    }
    plan.path.emplace_back(x, y);
  }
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

FileExportReport exportRobotPath(const session::Session& session, const fs::path& output) {
  const std::string ext = output.extension().string();
  if (ext != ".yaml" && ext != ".yml" && ext != ".csv") {
    throw ExportError(output.string() + ": the robot path is written as .yaml, .yml or .csv");
  }
  const planning::CoveragePlan plan = storedPlan(session);
  io::writeFileAtomically(output, ext == ".csv" ? planning::planRobotPathCsv(plan) : planning::planRobotPathYaml(plan));
  return {{output}};
}

}  // namespace mapstation::pipeline
