#include "mapstation/planning/uncovered_area.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace mapstation::planning {
namespace {

// The offsets (dx, dy) of the cells whose centres lie within `reach` cells of a cell's centre,
// nearest first (a search for any cell of a mask among them stops early where there is one).
std::vector<std::pair<int, int>> discOffsets(double reach) {
  const int r = static_cast<int>(std::floor(reach));
  std::vector<std::pair<int, int>> out;
  for (int dy = -r; dy <= r; ++dy)
    for (int dx = -r; dx <= r; ++dx)
      if (dx * dx + dy * dy <= reach * reach) out.emplace_back(dx, dy);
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
  // The same reach as SweptDisc's stamp: centres within radius + half a cell. Only the free cells
  // left uncovered are classified, each by a look at the disc around it (the distance transforms
  // of the whole grid this took before were most of the checks on maps with free specks all over).
  const double reach = cover_radius / cs.resolution + 0.5 + 1e-6;
  const std::vector<std::pair<int, int>> disc = discOffsets(reach);
  const bool any_cspace = cs.cspace_cells > 0;
  for (int y = 0; y < cs.free.height; ++y) {
    for (int x = 0; x < cs.free.width; ++x) {
      if (!cs.free.on(x, y) || covered.on(x, y)) continue;
      if (cs.reachable.on(x, y)) {
        out.missed_reachable_m2 += cell_area;
      } else if (anyWithin(cs.reachable, x, y, disc)) {
        out.missed_within_reach_m2 += cell_area;
      } else if (any_cspace && anyWithin(cs.cspace, x, y, disc)) {
        out.disconnected_m2 += cell_area;
      } else {
        out.too_narrow_m2 += cell_area;
      }
    }
  }
  return out;
}

}  // namespace mapstation::planning
