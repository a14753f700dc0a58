#pragma once
// The candidate sweeps of every cell of a decomposition: the E-GTSP's clusters (one per cell) and
// nodes (one per sweep: direction x start corner x first-lane direction). Private to the planner.
#include <Eigen/Core>
#include <vector>

#include "mapstation/planning/boustrophedon_decomposition.hpp"
#include "mapstation/planning/cell_sweeps.hpp"
#include "mapstation/planning/configuration_space.hpp"
#include "mapstation/planning/coverage_planner.hpp"
#include "mapstation/planning/grid_paths.hpp"
#include "mapstation/planning/time_model.hpp"

namespace mapstation::planning {

struct NodeSet {
  std::vector<Sweep> sweeps;  // node id = index
  std::vector<std::vector<int>> clusters;
  std::vector<Eigen::Vector2d> cluster_position;
  std::size_t built = 0;               // sweeps made, before the keep slack dropped any
  std::size_t prescreened = 0;         // directions not swept in full (SweepKeep's margins)
};

// Which directions' sweeps a cell keeps: CoveragePlanOptions::sweep_keep_slack,
// sweep_prescreen_margin and sweep_variant_margin (negative: off).
struct SweepKeep {
  double slack = -1.0;
  double prescreen_margin = -1.0;
  double variant_margin = -1.0;
};

// Per cell of `d` the sweeps along the cell's own direction, the map's `directions` and (with
// cell_directions) the cell outline's edge directions, pruned to those within keep.slack of the
// cell's best (negative: all); (b) keeps the best direction only, (a) the decomposition's. With
// the slack and its margins, a direction whose estimate or first sweep is far beyond the slack is
// not swept in full. `turns` (made for `limits`) keeps the U-turn shapes for the other
// decompositions.
NodeSet buildSweeps(const Decomposition& d, const ConfigurationSpace& cs, GridPaths& paths,
                    const std::vector<double>& directions, PlannerVariant variant, double spacing,
                    const KinematicLimits& limits, bool rounded_turns, const SweepKeep& keep, bool cell_directions,
                    RampedUTurns& turns);

}  // namespace mapstation::planning
