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
};

// Per cell of `d` the sweeps along the cell's own direction, the map's `directions` and (with
// cell_directions) the cell outline's edge directions, pruned to those within keep_slack of the
// cell's best (negative: all); (b) keeps the best direction only, (a) the decomposition's. `turns`
// (made for `limits`) keeps the U-turn shapes for the other decompositions.
NodeSet buildSweeps(const Decomposition& d, const ConfigurationSpace& cs, GridPaths& paths,
                    const std::vector<double>& directions, PlannerVariant variant, double spacing,
                    const KinematicLimits& limits, bool rounded_turns, double keep_slack, bool cell_directions,
                    RampedUTurns& turns);

}  // namespace mapstation::planning
