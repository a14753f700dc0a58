#include "mapstation/planning/uncovered_area.hpp"

#include "grid_distance.hpp"

namespace mapstation::planning {
namespace {

// Distance (cells, centre to centre, exact Euclidean) from every cell to the nearest cell of `m`,
// on the calling thread (grid_distance.hpp).
DistanceField distanceTo(const Mask& m) {
  Mask outside(m.width, m.height);
  for (std::size_t i = 0; i < m.v.size(); ++i) outside.v[i] = m.v[i] ? 0 : 1;
  return exactDistance(outside, false);
}

}  // namespace

UncoveredArea classifyUncovered(const ConfigurationSpace& cs, const Mask& covered, double cover_radius) {
  UncoveredArea out;
  const double cell_area = cs.resolution * cs.resolution;
  // The same reach as SweptDisc's stamp: centres within radius + half a cell.
  const double reach = cover_radius / cs.resolution + 0.5 + 1e-6;
  const DistanceField to_reachable = distanceTo(cs.reachable);
  const bool any_cspace = cs.cspace_cells > 0;
  // One component (the usual case): the configuration space is the reachable part, same distances.
  const bool one_component = cs.cspace_cells == cs.reachable_cells;
  const DistanceField to_cspace = any_cspace && !one_component ? distanceTo(cs.cspace) : DistanceField();
  const DistanceField& to_any = one_component ? to_reachable : to_cspace;
  for (int y = 0; y < cs.free.height; ++y) {
    for (int x = 0; x < cs.free.width; ++x) {
      if (!cs.free.on(x, y) || covered.on(x, y)) continue;
      if (cs.reachable.on(x, y)) {
        out.missed_reachable_m2 += cell_area;
      } else if (to_reachable.distance(static_cast<std::size_t>(y) * cs.free.width + x) <= reach) {
        out.missed_within_reach_m2 += cell_area;
      } else if (any_cspace && to_any.distance(static_cast<std::size_t>(y) * cs.free.width + x) <= reach) {
        out.disconnected_m2 += cell_area;
      } else {
        out.too_narrow_m2 += cell_area;
      }
    }
  }
  return out;
}

}  // namespace mapstation::planning
