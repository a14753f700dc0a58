// Is the session's plan still the plan of its grid (see plan_staleness.hpp)?
#include "mapstation/session/plan_staleness.hpp"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <sstream>

#include "mapstation/io/error.hpp"
#include "mapstation/planning/coverage_check.hpp"
#include "mapstation/planning/coverage_planner.hpp"
#include "mapstation/session/plan_csv.hpp"
#include "mapstation/session/session_parts.hpp"

namespace mapstation::session {
namespace {

class Fnv1a {
 public:
  void bytes(const void* data, std::size_t n) {
    const auto* p = static_cast<const std::uint8_t*>(data);
    for (std::size_t i = 0; i < n; ++i) h_ = (h_ ^ p[i]) * 0x100000001b3ull;
  }
  void integer(std::int64_t v) { bytes(&v, sizeof v); }
  // Rounded to `step` first: the YAML a save writes keeps only so many digits.
  void rounded(double v, double step) { integer(static_cast<std::int64_t>(std::llround(v / step))); }
  std::uint64_t value() const { return h_; }

 private:
  std::uint64_t h_ = 0xcbf29ce484222325ull;
};

double number(const nlohmann::json& j, const char* key, double fallback) {
  if (!j.is_object()) return fallback;
  const auto it = j.find(key);
  return it != j.end() && it->is_number() ? it->get<double>() : fallback;
}

}  // namespace

std::string gridFingerprint(const mapping::GridLayers& layers) {
  const geometry::OccupancyGrid& g = layers.grid;
  Fnv1a h;
  h.integer(g.width);
  h.integer(g.height);
  h.rounded(g.resolution, 1e-6);
  h.rounded(g.origin_x, 1e-4);
  h.rounded(g.origin_y, 1e-4);
  h.rounded(g.origin_yaw, 1e-6);
  for (const geometry::Occupancy c : g.cells) {
    const auto v = static_cast<std::uint8_t>(c);
    h.bytes(&v, 1);
  }
  // Positions of the no-go cells only: an empty mask and an all-zero one are the same grid.
  h.integer(-1);
  for (std::size_t i = 0; i < layers.nogo.nogo.size(); ++i) {
    if (layers.nogo.nogo[i]) h.integer(static_cast<std::int64_t>(i));
  }
  char text[32];
  std::snprintf(text, sizeof text, "fnv1a64:%016llx", static_cast<unsigned long long>(h.value()));
  return text;
}

std::string PlanStaleness::summary() const {
  if (!has_plan) return "no plan";
  if (!error.empty()) return "cannot check the plan against the grid: " + error;
  std::string s;
  if (made_from.empty()) {
    s = "staleness unknown: the plan does not record the grid it was made from (planned by an older version)";
  } else if (stale) {
    s = "stale: made from another grid (" + made_from + ", the grid is now " + current + ")";
  } else {
    s = "up to date: made from the current grid";
  }
  s += "; " + std::to_string(collisions) + (collisions == 1 ? " collision" : " collisions") + " with the current grid";
  if (reported_collisions && *reported_collisions != collisions) {
    s += " (its report said " + std::to_string(*reported_collisions) + ")";
  }
  return s;
}

PlanStaleness checkPlanAgainstGrid(const std::vector<Eigen::Vector2d>& path_world, const nlohmann::json& report,
                                   const mapping::GridLayers& layers) {
  PlanStaleness out;
  out.has_plan = true;
  out.current = gridFingerprint(layers);
  if (report.is_object()) {
    const auto it = report.find(kPlanGridFingerprintKey);
    if (it != report.end() && it->is_string()) out.made_from = it->get<std::string>();
    const auto c = report.find("collisions");
    if (c != report.end() && c->is_number_unsigned()) out.reported_collisions = c->get<std::size_t>();
  }
  out.stale = !out.made_from.empty() && out.made_from != out.current;
  const nlohmann::json options = report.is_object() && report.contains("options") ? report["options"] : nlohmann::json();
  const double radius = number(options, "radius", planning::CoveragePlanOptions().radius);
  if (path_world.empty()) {
    out.error = "the plan has no waypoints";
    return out;
  }
  try {
    const geometry::OccupancyGrid& g = layers.grid;
    const planning::ConfigurationSpace cs = planning::buildConfigurationSpace(g, layers.nogo.nogo, radius, std::nullopt);
    // Map frame -> the grid's local frame (metres from the lower-left corner of cell 0, 0).
    const double c = std::cos(g.origin_yaw), s = std::sin(g.origin_yaw);
    std::vector<Eigen::Vector2d> local;
    local.reserve(path_world.size());
    for (const auto& p : path_world) {
      const Eigen::Vector2d d = p - Eigen::Vector2d(g.origin_x, g.origin_y);
      local.emplace_back(c * d.x() + s * d.y(), -s * d.x() + c * d.y());
    }
    const planning::PathCheck check = planning::checkPath(cs, local);
    out.collisions = check.collisions;
    out.min_clearance_m = check.min_clearance_m;
  } catch (const std::exception& e) {
    // E.g. the grid has no free cell left: every segment of the path is then in collision.
    out.error = e.what();
  }
  return out;
}

PlanStaleness checkSessionPlan(const Session& session) {
  PlanStaleness out;
  if (session.plan.empty() || session.grid_map.empty()) return out;
  out.has_plan = true;
  try {
    const auto plan = planOf(session);
    const auto layers = gridOf(session);
    if (!plan || !layers) {
      out.error = "the plan or the grid is missing";
      return out;
    }
    return checkPlanAgainstGrid(planPathFromCsv(plan->csv, session.resolve(session.plan)), plan->report, *layers);
  } catch (const std::exception& e) {
    out.error = e.what();
  }
  return out;
}

std::vector<Eigen::Vector2d> planPathFromCsv(const std::string& csv, const std::filesystem::path& file) {
  return parsePlanCsv(csv, file).xy;
}

}  // namespace mapstation::session
