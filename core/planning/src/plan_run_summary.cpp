// CoveragePlan::run(): the plan's figures in the vocabulary every result shares; its one-line
// summaries.
#include "mapstation/planning/coverage_planner.hpp"

#include <cstdio>
#include <string>

namespace mapstation::planning {

std::string CoveragePlan::summary() const {
  char buf[700];
  std::snprintf(buf, sizeof buf,
                "%s: %d cells, %zu sweep candidates, coverage time %.1f s, length %.1f m, %d turns, covered %.2f %% of "
                "%.1f m² reachable, %zu collisions, %d fill-in runs, %.2f s runtime",
                variant.c_str(), decomposition.cell_count, sweep_candidates, coverage_time_s, length_m, turns,
                100.0 * covered_fraction, reachable_area_m2, collisions, fill_in_runs, runtime_s);
  return buf;
}

std::string CoveragePlan::uncoveredSummary() const {
  char buf[400];
  std::snprintf(buf, sizeof buf,
                "uncovered free area %.2f m²: %.2f m² reachable but missed, %.2f m² within cover reach but missed, "
                "%.2f m² not connected to the start, %.2f m² too narrow for the robot",
                uncovered.total_m2(), uncovered.missed_reachable_m2, uncovered.missed_within_reach_m2,
                uncovered.disconnected_m2, uncovered.too_narrow_m2);
  return buf;
}

common::RunSummary CoveragePlan::run() const {
  common::RunSummary out;
  if (path.empty()) {
    out.status = common::RunStatus::NotRun;
  } else if (termination == "generation budget" || termination == "time limit") {
    out.status = common::RunStatus::Stopped;  // a usable plan; more search might have shortened it
  } else {
    out.status = common::RunStatus::Converged;  // stalled, or nothing left to search
  }
  out.termination = termination;
  out.message = path.empty() ? "planCoverage was not run" : summary();
  out.iterations_given = tour_generations_given;
  out.iterations_used = tour.generations;
  out.seconds = runtime_s;
  out.phases = timings;
  return out;
}

}  // namespace mapstation::planning
