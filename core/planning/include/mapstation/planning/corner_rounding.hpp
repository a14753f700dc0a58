#pragma once
// Rounded corners: the time model stops the robot at every vertex turning more than the sharp-turn
// angle (5°), and a stop costs about v_max / a_max (3.3 s at 1 m/s, 0.3 m/s²) over driving on.
// Lane detours around small obstacles, lane ends at ragged walls and grid-A* transfers have
// thousands of such vertices on cluttered maps. This replaces a sharp vertex (or a run of up to a
// few vertices turning the same way) by a circular arc tangent to the lines in and out, drawn as
// chords that each turn by less than the sharp-turn angle, so the time model (and the checker)
// drive it as a curve at sqrt(a_max / curvature) instead of stopping. An arc is used only where
// every chord is free, it stays within `max_deviation_m` of the vertices it replaces (coverage)
// and it uses at most half of each neighbouring segment (the next corner gets the other half).
#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "mapstation/planning/grid_paths.hpp"
#include "mapstation/planning/time_model.hpp"

namespace mapstation::planning {

struct CornerRoundingOptions {
  double max_chord_turn_deg = 4.0;  // below the 5° stop, with room for the CSV's 0.1 mm rounding
  double min_chord_m = 0.012;       // shorter chords would turn too much once rounded to 0.1 mm
  // How far the arc may pass from a replaced vertex: lane ends lose a sliver of coverage that the
  // fill-in makes up (0.05-0.12 m measured on the grid maps: 0.1 best).
  double max_deviation_m = 0.10;
  int max_merged_vertices = 4;      // vertices one arc may replace (at most 16)
};

struct CornerRoundingResult {
  std::size_t rounded = 0;             // arcs drawn
  std::vector<std::size_t> new_index;  // per input vertex: its index (or its arc's first vertex) in the output
};

// Rounds the sharp vertices of `path` (local metres) with index in [first, last) (last = 0: to the
// end); the path's two ends never move. `flags` (empty, or one per vertex) follow the vertices: an
// arc takes the flag of the first vertex it replaces.
CornerRoundingResult roundCorners(std::vector<Eigen::Vector2d>& path, std::vector<std::uint8_t>* flags,
                                  const GridPaths& paths, const KinematicLimits& limits,
                                  const CornerRoundingOptions& options = {}, std::size_t first = 0,
                                  std::size_t last = 0);

}  // namespace mapstation::planning
