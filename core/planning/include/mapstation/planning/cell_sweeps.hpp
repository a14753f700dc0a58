#pragma once
// Boustrophedon sweeps of one cell: parallel lanes along a direction, spaced so that the coverage
// discs of neighbouring lanes meet (2·radius·(1 - overlap)), the outer lanes half a spacing inside
// the cell. Four variants per direction: the lanes taken from either side (start corner) and the
// first lane driven either way (direction of travel). Lanes are clipped to the cell and to the
// configuration space; a lane the cell splits into several runs is driven run by run, and any
// connection the straight segment cannot make goes around obstacles (a grid search, grid_paths.hpp).
#include <Eigen/Core>
#include <utility>
#include <limits>
#include <vector>

#include "mapstation/planning/configuration_space.hpp"
#include "mapstation/planning/grid_paths.hpp"
#include "mapstation/planning/ramped_uturn.hpp"
#include "mapstation/planning/time_model.hpp"

namespace mapstation::planning {

using Segment = std::pair<Eigen::Vector2d, Eigen::Vector2d>;

struct CellLanes {
  double angle = 0.0;
  std::vector<std::vector<Segment>> lanes;  // per lane (in offset order) its runs in travel order (+direction)
  std::size_t runs = 0;
};

// The lanes through the grid cells for which `inside(x, y)` holds (label == cell and passable).
// `pixels` are the cells' grid coordinates (to find the extent); spacing in metres.
template <class Inside>
CellLanes computeLanes(const std::vector<Eigen::Vector2i>& pixels, Inside inside, double angle, double spacing_m,
                       double resolution);

struct Sweep {
  int cell = -1;
  double angle = 0.0;
  int variant = 0;  // bit 0: lanes in reverse offset order, bit 1: first lane driven backwards
  std::vector<Eigen::Vector2d> path;  // local metres
  double time = 0.0, length = 0.0;
  int lanes = 0;
};

// The four variants of sweeping `lanes` (empty when the cell has no lane). With a lane `spacing`
// (m, > 0) neighbouring lanes are joined by ramped U-turns (ramped_uturn.hpp: the apex at the lane
// ends, braking inside the curve), else by a half circle beyond the lane ends, where the free
// space allows, and the other sharp corners are rounded (corner_rounding.hpp). With
// max_link_expansions > 0 a variant whose run-to-run link is not found within that many grid
// cells of search is left out. `turns` (made for `limits`; none: a cache of this call's own) keeps
// the U-turn shapes for the next call. When the first variant built takes longer than
// `give_up_above_s`, the variants with other links are not built (the first and its reverse are
// returned, and *gave_up says so): a caller that drops sweeps slower than that learns it at half
// the cost.
std::vector<Sweep> sweepVariants(int cell, const CellLanes& lanes, GridPaths& paths, const KinematicLimits& limits,
                                 double spacing = 0.0, std::size_t max_link_expansions = 0,
                                 RampedUTurns* turns = nullptr,
                                 double give_up_above_s = std::numeric_limits<double>::infinity(),
                                 bool* gave_up = nullptr);

}  // namespace mapstation::planning

#include "mapstation/planning/cell_sweeps_impl.hpp"
