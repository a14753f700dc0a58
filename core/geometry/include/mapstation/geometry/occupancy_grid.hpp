#pragma once
// A 2D occupancy grid in the ROS map_server convention: row 0 is the bottom row (y up), the
// origin is the pose of the lower-left corner of cell (0, 0) in the map frame.
#include <cstdint>
#include <vector>

namespace mapstation::geometry {

enum class Occupancy : std::int8_t { Unknown = -1, Free = 0, Occupied = 100 };

struct OccupancyGrid {
  int width = 0;   // cells along x
  int height = 0;  // cells along y
  double resolution = 0.05;  // metres per cell
  double origin_x = 0.0, origin_y = 0.0, origin_yaw = 0.0;
  std::vector<Occupancy> cells;  // row-major, index = y * width + x

  OccupancyGrid() = default;
  OccupancyGrid(int w, int h, double res, Occupancy fill = Occupancy::Unknown)
      : width(w), height(h), resolution(res), cells(static_cast<std::size_t>(w) * h, fill) {}

  bool inside(int x, int y) const { return x >= 0 && y >= 0 && x < width && y < height; }
  Occupancy at(int x, int y) const { return cells[static_cast<std::size_t>(y) * width + x]; }
  Occupancy& at(int x, int y) { return cells[static_cast<std::size_t>(y) * width + x]; }
  std::size_t count(Occupancy value) const;
  // Free area in square metres.
  double freeArea() const { return static_cast<double>(count(Occupancy::Free)) * resolution * resolution; }
};

}  // namespace mapstation::geometry
