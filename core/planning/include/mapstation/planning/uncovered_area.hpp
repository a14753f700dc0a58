#pragma once
// Why the free area a plan leaves uncovered stays uncovered. Every free cell (outside the no-go
// zones) the path's coverage disc does not reach falls in exactly one of these categories, tried
// in this order (cover reach = the coverage radius plus half a cell, the checker's convention):
//   missed_reachable    the robot centre may stand there (reachable configuration space): the
//                       sweeps and fill-in left it (the coverage target stops the fill-in short);
//   missed_within_reach the disc cannot stand there, but the cell is within cover reach of a
//                       reachable cell, so a path could have covered it and this one did not;
//   disconnected        out of cover reach of the reachable cells, but within cover reach of a
//                       configuration-space cell of another component: the robot fits there but
//                       cannot get there from the start (narrow passage or separate room);
//   too_narrow          out of cover reach of every cell where the robot disc fits at all: corners
//                       and gaps too narrow for the disc, beyond its coverage radius.
#include "mapstation/planning/configuration_space.hpp"

namespace mapstation::planning {

struct UncoveredArea {
  double missed_reachable_m2 = 0.0, missed_within_reach_m2 = 0.0, disconnected_m2 = 0.0, too_narrow_m2 = 0.0;
  double total_m2() const { return missed_reachable_m2 + missed_within_reach_m2 + disconnected_m2 + too_narrow_m2; }
};

// How the uncovered cells outside the reachable part are told apart: the same classes either way;
// Auto takes the least work for the grid at hand.
enum class UncoveredMethod { Auto, PerCellDisc, StampedDisc, DistanceTransforms };

// `covered`: the cells the path's coverage disc swept (SweptDisc::covered()); `cover_radius` in m.
UncoveredArea classifyUncovered(const ConfigurationSpace& cs, const Mask& covered, double cover_radius,
                                UncoveredMethod method = UncoveredMethod::Auto);

}  // namespace mapstation::planning
