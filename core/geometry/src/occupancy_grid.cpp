#include "mapstation/geometry/occupancy_grid.hpp"

#include <algorithm>

namespace mapstation::geometry {

std::size_t OccupancyGrid::count(Occupancy value) const {
  return static_cast<std::size_t>(std::count(cells.begin(), cells.end(), value));
}

}  // namespace mapstation::geometry
