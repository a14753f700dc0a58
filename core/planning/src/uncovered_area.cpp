#include "mapstation/planning/uncovered_area.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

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

// The offsets (dx, dy) of the cells whose centres lie within `reach` cells of a cell's centre,
// nearest first (a search for any cell of a mask among them stops early where there is one).
std::vector<std::pair<int, int>> discOffsets(double reach) {
  const int r = static_cast<int>(std::floor(reach));
  std::vector<std::pair<int, int>> out;
  for (int dy = -r; dy <= r; ++dy)
    for (int dx = -r; dx <= r; ++dx)
      // As the distance transforms compare it: the float root of the squared distance.
      if (std::sqrt(static_cast<float>(dx * dx + dy * dy)) <= reach) out.emplace_back(dx, dy);
  std::stable_sort(out.begin(), out.end(), [](const auto& a, const auto& b) {
    return a.first * a.first + a.second * a.second < b.first * b.first + b.second * b.second;
  });
  return out;
}

bool anyWithin(const Mask& m, int x, int y, const std::vector<std::pair<int, int>>& disc) {
  for (const auto& [dx, dy] : disc)
    if (m.on(x + dx, y + dy)) return true;
  return false;
}

}  // namespace

UncoveredArea classifyUncovered(const ConfigurationSpace& cs, const Mask& covered, double cover_radius) {
  UncoveredArea out;
  const double cell_area = cs.resolution * cs.resolution;
  // The same reach as SweptDisc's stamp: centres within radius + half a cell.
  const double reach = cover_radius / cs.resolution + 0.5 + 1e-6;
  const bool any_cspace = cs.cspace_cells > 0;
  const int w = cs.free.width;
  std::size_t to_classify = 0;  // uncovered free cells outside the reachable part
  for (int y = 0; y < cs.free.height; ++y)
    for (int x = 0; x < w; ++x) to_classify += cs.free.on(x, y) && !covered.on(x, y) && !cs.reachable.on(x, y);
  // Each of those by a look at the disc around it, or by two distance transforms of the whole
  // grid, whichever is less work: a few cells on a large grid of free specks (strands_tsc_1701)
  // or many cells in wide discs (a 0.02 m map's band along the walls, 530 cells a disc).
  const std::vector<std::pair<int, int>> disc = discOffsets(reach);
  const bool by_disc = static_cast<double>(to_classify) * static_cast<double>(disc.size()) <=
                       30.0 * static_cast<double>(cs.free.v.size());
  DistanceField to_reachable, to_cspace;
  if (!by_disc) {
    to_reachable = distanceTo(cs.reachable);
    if (any_cspace) to_cspace = cs.cspace_cells == cs.reachable_cells ? to_reachable : distanceTo(cs.cspace);
  }
  const auto near = [&](const Mask& m, const DistanceField& field, int x, int y) {
    return by_disc ? anyWithin(m, x, y, disc) : field.distance(static_cast<std::size_t>(y) * w + x) <= reach;
  };
  for (int y = 0; y < cs.free.height; ++y) {
    for (int x = 0; x < w; ++x) {
      if (!cs.free.on(x, y) || covered.on(x, y)) continue;
      if (cs.reachable.on(x, y)) {
        out.missed_reachable_m2 += cell_area;
      } else if (near(cs.reachable, to_reachable, x, y)) {
        out.missed_within_reach_m2 += cell_area;
      } else if (any_cspace && near(cs.cspace, to_cspace, x, y)) {
        out.disconnected_m2 += cell_area;
      } else {
        out.too_narrow_m2 += cell_area;
      }
    }
  }
  return out;
}

}  // namespace mapstation::planning
