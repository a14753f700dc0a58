#include "mapstation/planning/configuration_space.hpp"

#include <cmath>
#include <limits>
#include <string>

#include "grid_distance.hpp"

namespace mapstation::planning {

std::size_t Mask::count() const {
  std::size_t n = 0;
  for (auto c : v) n += c != 0;
  return n;
}

Eigen::Vector2i ConfigurationSpace::cellOf(const Eigen::Vector2d& p) const {
  return {static_cast<int>(std::floor(p.x() / resolution)), static_cast<int>(std::floor(p.y() / resolution))};
}

bool ConfigurationSpace::reachableAt(const Eigen::Vector2d& p) const {
  const Eigen::Vector2i c = cellOf(p);
  return reachable.on(c.x(), c.y());
}

ConfigurationSpace buildConfigurationSpace(const geometry::OccupancyGrid& grid, const std::vector<std::uint8_t>& nogo,
                                           double radius, const std::optional<Eigen::Vector2d>& start_local) {
  const int w = grid.width, h = grid.height;
  if (w <= 0 || h <= 0) throw PlanningError("the map is empty (0 cells)");
  if (!nogo.empty() && nogo.size() != grid.cells.size()) {
    throw PlanningError("the no-go mask is " + std::to_string(nogo.size()) + " cells, the map " +
                        std::to_string(grid.cells.size()));
  }
  ConfigurationSpace cs;
  cs.resolution = grid.resolution;
  cs.radius = radius;
  cs.free = Mask(w, h);
  for (std::size_t i = 0; i < grid.cells.size(); ++i) {
    cs.free.v[i] = grid.cells[i] == geometry::Occupancy::Free && (nogo.empty() || nogo[i] == 0);
  }
  if (cs.free.count() == 0) throw PlanningError("the map has no free space (no free cell outside the no-go zones)");

  // Distance transform over a one-cell border of obstacles: outside the grid is not drivable. On
  // the calling thread (grid_distance.hpp): the plan is measured on one thread.
  cs.clearance = std::move(exactDistance(cs.free).dist);
  const double need = radius / grid.resolution + kClearanceMarginCells;
  cs.cspace = Mask(w, h);
  for (std::size_t i = 0; i < cs.clearance.size(); ++i) cs.cspace.v[i] = cs.clearance[i] >= need;
  cs.cspace_cells = cs.cspace.count();

  std::optional<Eigen::Vector2i> start_cell;
  if (start_local) {
    const Eigen::Vector2i c = cs.cellOf(*start_local);
    if (!cs.free.inside(c.x(), c.y())) {
      throw PlanningError("the start lies outside the map");
    }
    if (!cs.free.on(c.x(), c.y())) {
      const auto occ = grid.at(c.x(), c.y());
      throw PlanningError(std::string("the start lies inside an obstacle (the cell is ") +
                          (occ == geometry::Occupancy::Occupied ? "occupied"
                           : occ == geometry::Occupancy::Unknown ? "unknown" : "a no-go zone") + ")");
    }
    start_cell = c;
  }
  if (cs.cspace_cells == 0) {
    throw PlanningError("the robot (radius " + std::to_string(radius) + " m) fits nowhere in the free space");
  }

  // 4-connected components: the path search never cuts a corner, so two parts touching only
  // diagonally are not one drivable region. Flood fills over a byte mask (a label per cell of the
  // whole grid was most of this step's memory on large maps).
  std::vector<std::int32_t> stack;
  const auto flood = [&](std::size_t seed, Mask& into) {  // marks seed's component in `into`
    return floodFill4(cs.cspace, seed, stack, [&into](std::size_t j) {
      if (into.v[j]) return false;
      into.v[j] = 1;
      return true;
    });
  };
  std::size_t chosen = 0;
  if (start_cell) {
    // The start's component; a start a little too close to a wall snaps to the nearest cell
    // where the disc fits (within one radius), anything farther is refused.
    const int sx = start_cell->x(), sy = start_cell->y();
    const int reach = static_cast<int>(std::ceil(radius / grid.resolution)) + 1;
    double best = std::numeric_limits<double>::infinity();
    Eigen::Vector2i snap(sx, sy);
    for (int dy = -reach; dy <= reach; ++dy) {
      for (int dx = -reach; dx <= reach; ++dx) {
        const int x = sx + dx, y = sy + dy;
        if (!cs.cspace.on(x, y)) continue;
        const double d = dx * dx + dy * dy;
        if (d < best) best = d, snap = {x, y};
      }
    }
    if (!std::isfinite(best)) {
      throw PlanningError("the start is too close to an obstacle: the robot (radius " + std::to_string(radius) +
                          " m) does not fit there");
    }
    chosen = static_cast<std::size_t>(snap.y()) * w + snap.x();
    cs.start_snapped = snap != *start_cell;
    cs.start = cs.start_snapped ? cs.centre(snap.x(), snap.y()) : *start_local;
  } else {
    // The largest component, the first in raster order of its first cell among equals.
    Mask seen(w, h);
    std::size_t best_area = 0;
    for (std::size_t i = 0; i < seen.v.size(); ++i) {
      if (!cs.cspace.v[i] || seen.v[i]) continue;
      const std::size_t area = flood(i, seen);
      if (area > best_area) best_area = area, chosen = i;
    }
  }
  cs.reachable = Mask(w, h);
  flood(chosen, cs.reachable);
  cs.reachable_cells = cs.reachable.count();
  return cs;
}

}  // namespace mapstation::planning
