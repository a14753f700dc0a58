// CoveragePlan::run(): the plan's figures in the vocabulary every result shares.
#include "mapstation/planning/coverage_planner.hpp"

namespace mapstation::planning {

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
