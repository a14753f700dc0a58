// CoveragePlanOptions::validate() and the planner variants' names.
#include <cmath>
#include <string>

#include "mapstation/planning/coverage_planner.hpp"

namespace mapstation::planning {

const char* plannerVariantName(PlannerVariant v) {
  switch (v) {
    case PlannerVariant::Full: return "full";
    case PlannerVariant::OneDirection: return "one-direction";
    case PlannerVariant::GlobalGreedy: return "global-greedy";
    case PlannerVariant::NaiveLanes: return "naive-lanes";
  }
  return "?";
}

std::string CoveragePlanOptions::validate() const {
  if (!(radius > 0.0) || !std::isfinite(radius)) return "radius must be a positive number (m)";
  if (const std::string p = limits.validate(); !p.empty()) return p;
  if (!(overlap >= 0.0 && overlap <= 0.9)) return "overlap must be within [0, 0.9]";
  if (start && !start->allFinite()) return "start must be finite";
  if (!(time_limit_s >= 0.0) || !std::isfinite(time_limit_s)) return "time_limit must be >= 0 (s, 0: none)";
  if (tour_generations < 0 || tour_generations > 1000000) return "generations must be within [0, 1000000]";
  if (!(coverage_target >= 0.0 && coverage_target <= 1.0)) return "coverage_target must be within [0, 1]";
  if (max_directions < 1 || max_directions > 12) return "max_directions must be within [1, 12]";
  if (max_decompositions < 1) return "max_decompositions must be at least 1";
  if (searched_decompositions < 1) return "searched_decompositions must be at least 1";
  if (completed_decompositions < 1) return "completed_decompositions must be at least 1";
  if (!std::isfinite(textbook_cell_ratio)) return "textbook_cell_ratio must be a number (negative: always)";
  if (!std::isfinite(complete_slack)) return "complete_slack must be a number (negative: complete all)";
  if (!std::isfinite(refine_slack)) return "refine_slack must be a number (negative: refine the best two)";
  if (!(simplify_tolerance_cells >= 0.0)) return "simplify_tolerance must be >= 0";
  if (!(min_cell_lane_areas >= 0.0)) return "min_cell_lane_areas must be >= 0";
  if (!(small_obstacle_lane_areas >= 0.0) || !std::isfinite(small_obstacle_lane_areas))
    return "small_obstacle_lane_areas must be >= 0";
  if (!std::isfinite(sweep_keep_slack)) return "sweep_keep_slack must be a number (negative: keep all)";
  if (!std::isfinite(sweep_prescreen_margin)) return "sweep_prescreen_margin must be a number (negative: off)";
  if (!std::isfinite(sweep_variant_margin)) return "sweep_variant_margin must be a number (negative: off)";
  if (!(working_grid_coverage_floor >= 0.0 && working_grid_coverage_floor <= 1.0))
    return "working_grid_coverage_floor must be within [0, 1]";
  return {};
}

}  // namespace mapstation::planning
