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

// A cell of `m` with a 4-neighbour outside it (or off the grid).
bool onBoundary(const Mask& m, int x, int y) {
  return !m.on(x - 1, y) || !m.on(x + 1, y) || !m.on(x, y - 1) || !m.on(x, y + 1);
}

std::size_t boundaryCells(const Mask& m) {
  std::size_t n = 0;
  for (int y = 0; y < m.height; ++y)
    for (int x = 0; x < m.width; ++x) n += m.on(x, y) && onBoundary(m, x, y);
  return n;
}

// The cells anyWithin(m, x, y, disc) finds: m itself and the disc around each of its boundary
// cells. That is all of them: the cell of m nearest to a cell outside it lies on m's boundary
// (from an inner one, a step towards the outside cell stays in m and comes nearer), and the disc
// holds every offset nearer than one it holds (and is symmetric).
Mask withinReach(const Mask& m, const std::vector<std::pair<int, int>>& disc) {
  Mask out(m.width, m.height);
  for (int y = 0; y < m.height; ++y) {
    for (int x = 0; x < m.width; ++x) {
      if (!m.on(x, y)) continue;
      out.at(x, y) = 1;
      if (!onBoundary(m, x, y)) continue;
      for (const auto& [dx, dy] : disc) {
        const int nx = x + dx, ny = y + dy;
        if (nx >= 0 && ny >= 0 && nx < m.width && ny < m.height) out.at(nx, ny) = 1;
      }
    }
  }
  return out;
}

}  // namespace

UncoveredArea classifyUncovered(const ConfigurationSpace& cs, const Mask& covered, double cover_radius,
                                UncoveredMethod method) {
  UncoveredArea out;
  const double cell_area = cs.resolution * cs.resolution;
  // The same reach as SweptDisc's stamp: centres within radius + half a cell.
  const double reach = cover_radius / cs.resolution + 0.5 + 1e-6;
  const bool any_cspace = cs.cspace_cells > 0;
  const int w = cs.free.width;
  std::size_t to_classify = 0;  // uncovered free cells outside the reachable part
  for (int y = 0; y < cs.free.height; ++y)
    for (int x = 0; x < w; ++x) to_classify += cs.free.on(x, y) && !covered.on(x, y) && !cs.reachable.on(x, y);
  // Each of those by a look at the disc around it, by the disc stamped once around the boundary
  // of the reachable part (and of the configuration space), or by two distance transforms of the
  // whole grid, whichever is less work: a few cells on a large grid of free specks
  // (strands_tsc_1701), many cells beside a short boundary (giraff_sarmis2, half of whose free
  // cells lie outside the reachable part: the plan's checks 2.0 -> 1.8 ms), or many cells in wide
  // discs (a 0.02 m map's band along the walls, 530 cells a disc). All give the same classes.
  const std::vector<std::pair<int, int>> disc = discOffsets(reach);
  const double per_cell_work = static_cast<double>(to_classify) * static_cast<double>(disc.size());
  bool by_disc = per_cell_work <= 30.0 * static_cast<double>(cs.free.v.size());
  const bool separate_cspace = any_cspace && cs.cspace_cells != cs.reachable_cells;
  bool stamped = false;
  if (method == UncoveredMethod::Auto && by_disc && per_cell_work > static_cast<double>(cs.free.v.size())) {
    const std::size_t boundary = boundaryCells(cs.reachable) + (separate_cspace ? boundaryCells(cs.cspace) : 0);
    stamped = static_cast<double>(boundary) * static_cast<double>(disc.size()) < per_cell_work;
  } else if (method != UncoveredMethod::Auto) {
    stamped = method == UncoveredMethod::StampedDisc;
    by_disc = method == UncoveredMethod::PerCellDisc;
  }
  Mask near_reachable, near_cspace;
  DistanceField to_reachable, to_cspace;
  if (stamped) {
    near_reachable = withinReach(cs.reachable, disc);
    if (any_cspace) near_cspace = separate_cspace ? withinReach(cs.cspace, disc) : near_reachable;
  } else if (!by_disc) {
    to_reachable = distanceTo(cs.reachable);
    if (any_cspace) to_cspace = cs.cspace_cells == cs.reachable_cells ? to_reachable : distanceTo(cs.cspace);
  }
  const auto near = [&](const Mask& m, const Mask& stamp, const DistanceField& field, int x, int y) {
    if (stamped) return stamp.on(x, y);
    return by_disc ? anyWithin(m, x, y, disc) : field.distance(static_cast<std::size_t>(y) * w + x) <= reach;
  };
  for (int y = 0; y < cs.free.height; ++y) {
    for (int x = 0; x < w; ++x) {
      if (!cs.free.on(x, y) || covered.on(x, y)) continue;
      if (cs.reachable.on(x, y)) {
        out.missed_reachable_m2 += cell_area;
      } else if (near(cs.reachable, near_reachable, to_reachable, x, y)) {
        out.missed_within_reach_m2 += cell_area;
      } else if (any_cspace && near(cs.cspace, near_cspace, to_cspace, x, y)) {
        out.disconnected_m2 += cell_area;
      } else {
        out.too_narrow_m2 += cell_area;
      }
    }
  }
  return out;
}

}  // namespace mapstation::planning
