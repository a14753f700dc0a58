#pragma once
// Tiny hand-made occupancy grids for the planning tests.
#include <cmath>

#include "mapstation/geometry/occupancy_grid.hpp"

namespace mapstation::planning::test {

using geometry::Occupancy;
using geometry::OccupancyGrid;

// A w x h grid (cells) of `fill`.
inline OccupancyGrid blankGrid(int w, int h, double res = 0.05, Occupancy fill = Occupancy::Occupied) {
  return OccupancyGrid(w, h, res, fill);
}

// Sets the cells [x0, x1) x [y0, y1) to `value`.
inline void fillRect(OccupancyGrid& g, int x0, int y0, int x1, int y1, Occupancy value) {
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x)
      if (g.inside(x, y)) g.at(x, y) = value;
}

// A free rectangle of w x h metres rotated by `deg` about the grid centre, on an occupied grid.
inline OccupancyGrid rotatedRoom(double w_m, double h_m, double deg, double res = 0.05) {
  const int n = static_cast<int>(std::ceil(std::hypot(w_m, h_m) / res)) + 10;
  OccupancyGrid g(n, n, res, Occupancy::Occupied);
  const double c = std::cos(deg * M_PI / 180.0), s = std::sin(deg * M_PI / 180.0);
  for (int y = 0; y < n; ++y) {
    for (int x = 0; x < n; ++x) {
      const double px = (x + 0.5 - n / 2.0) * res, py = (y + 0.5 - n / 2.0) * res;
      const double u = c * px + s * py, v = -s * px + c * py;
      if (std::abs(u) < w_m / 2 && std::abs(v) < h_m / 2) g.at(x, y) = Occupancy::Free;
    }
  }
  return g;
}

}  // namespace mapstation::planning::test
