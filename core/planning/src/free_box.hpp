#pragma once
// The bounding box of a map's free cells, and the map cropped to it (private to the planner).
// Every cell outside the box is an obstacle, as the grid's outside is (the configuration space's
// one-cell padding), so the configuration space of the cropped map, its components (in the same
// raster order) and its uncovered area are those of the whole map cell for cell; the phases that
// scan or allocate the whole grid (distance transforms, decompositions, grid searches, coverage
// masks) work on the box only. Most real maps are mostly unknown around the mapped floor.
#include <cstdint>
#include <vector>

#include "mapstation/geometry/occupancy_grid.hpp"
#include "mapstation/planning/configuration_space.hpp"

namespace mapstation::planning {

struct GridBox {
  int x0 = 0, y0 = 0, w = 0, h = 0;  // map cells
  bool contains(double x_cells, double y_cells) const {
    return x_cells >= x0 && y_cells >= y0 && x_cells < x0 + w && y_cells < y0 + h;
  }
};

// The box of the free cells that are not no-go (`nogo`: empty or one byte per cell); the whole
// map when it has no such cell (the planner's own error then).
GridBox freeBox(const geometry::OccupancyGrid& map, const std::vector<std::uint8_t>& nogo);

// The cells of `box` as a grid of their own, its origin moved onto the box's corner (same yaw).
geometry::OccupancyGrid cropGrid(const geometry::OccupancyGrid& map, const GridBox& box);
// The bytes of `box` of a per-cell mask `mask` of width `width` (empty stays empty).
std::vector<std::uint8_t> cropMask(const std::vector<std::uint8_t>& mask, int width, const GridBox& box);

// The box of the reachable cells of `cs`, `margin` cells wider on every side (within the grid):
// the free cells of other components (specks of noise, rooms the robot cannot reach) may spread
// far beyond the part the plan covers.
GridBox reachableBox(const ConfigurationSpace& cs, int margin);
// `cs` on the cells of `box` (a box holding every reachable cell): the start moved into the box's
// frame, the cell counts of what lies inside it.
ConfigurationSpace cropConfigurationSpace(const ConfigurationSpace& cs, const GridBox& box);
// Per-cell labels of `box` put back on a width x height grid (-1 outside the box; empty stays empty).
std::vector<int> uncropLabels(const std::vector<int>& labels, const GridBox& box, int width, int height);

}  // namespace mapstation::planning
