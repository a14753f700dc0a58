#pragma once
// Where a plan's coverage time goes (planning_bench --diagnose): time and length in the sweeps,
// the transfers between them and the fill-in runs, the full stops in each, and the lanes (straight
// sweep pieces of at least a metre) with their mean length. Time per piece is the plan's own
// time model (plan.t), so the shares add up to plan.coverage_time_s.
#include <cstdio>
#include <string>
#include <vector>

#include "mapstation/planning/coverage_planner.hpp"

namespace mapstation::planning::bench {

struct TimeShare {
  double time_s = 0.0, length_m = 0.0;
  int stops = 0;
};

struct PlanBreakdown {
  TimeShare sweep, transfer, fill;
  int lanes = 0;
  double lane_length_m = 0.0;
};

inline PlanBreakdown breakdown(const CoveragePlan& plan) {
  PlanBreakdown b;
  const std::size_t n = plan.path.size();
  std::vector<std::uint8_t> in_sweep(n, 0);
  for (const auto& c : plan.cell_sweeps)
    for (std::size_t v = c.first_vertex; v < c.last_vertex && v < n; ++v) in_sweep[v] = 1;
  const bool naive = plan.cell_sweeps.empty();
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const bool fill = i + 1 < plan.fill_in.size() && plan.fill_in[i + 1];
    const double len = (plan.path[i + 1] - plan.path[i]).norm();
    // Naive lanes have no cell sweeps: a straight piece of a metre or more counts as a lane there.
    TimeShare& s = fill ? b.fill : ((in_sweep[i] || (naive && len >= 1.0)) ? b.sweep : b.transfer);
    s.time_s += plan.t[i + 1] - plan.t[i];
    s.length_m += len;
    if (i + 2 < n && plan.speed[i + 1] <= 1e-9 && len > 1e-9) ++s.stops;
    if (&s == &b.sweep && len >= 1.0) ++b.lanes, b.lane_length_m += len;
  }
  return b;
}

inline void printBreakdownHeader() {
  std::printf("%-26s %-13s %7s | %7s %7s %5s | %7s %7s %5s | %7s %7s %5s | %5s %6s\n", "map", "planner", "time_s",
              "sweep_s", "sweep_m", "stops", "trans_s", "trans_m", "stops", "fill_s", "fill_m", "stops", "lanes",
              "mean_m");
}

inline void printBreakdown(const std::string& map, const CoveragePlan& plan) {
  const PlanBreakdown b = breakdown(plan);
  std::printf("%-26s %-13s %7.0f | %7.0f %7.0f %5d | %7.0f %7.0f %5d | %7.0f %7.0f %5d | %5d %6.2f\n", map.c_str(),
              plan.variant.c_str(), plan.coverage_time_s, b.sweep.time_s, b.sweep.length_m, b.sweep.stops,
              b.transfer.time_s, b.transfer.length_m, b.transfer.stops, b.fill.time_s, b.fill.length_m, b.fill.stops,
              b.lanes, b.lanes ? b.lane_length_m / b.lanes : 0.0);
}

}  // namespace mapstation::planning::bench
