#pragma once
// The 2D walk of a ray over the grid cells it crosses, with the ray's height in each: the
// evidence for free space (a ray that crossed a cell just above the floor found nothing
// standing there) and for shadows (a ray that passed under an obstacle's lowest point).
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>

namespace mapstation::mapping::detail {

// Walks the ray from `origin` to `end` (x, y in cell units of a width x height grid, z in
// metres) with a 2D DDA (Amanatides & Woo 1987): calls visit(cell index, lowest ray height in
// the cell) for every crossed cell inside the grid, from the origin on, the end cell excluded
// (the ray stopped there). Stops early when visit returns false.
template <class Visit>
void walkRay(int width, int height, const Eigen::Vector3d& origin, const Eigen::Vector3d& end, Visit&& visit) {
  const double dx = end.x() - origin.x(), dy = end.y() - origin.y(), dz = end.z() - origin.z();
  int cx = static_cast<int>(std::floor(origin.x())), cy = static_cast<int>(std::floor(origin.y()));
  const int ex = static_cast<int>(std::floor(end.x())), ey = static_cast<int>(std::floor(end.y()));
  const int step_x = dx > 0 ? 1 : -1, step_y = dy > 0 ? 1 : -1;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  // Ray parameter t in [0, 1] at the next vertical / horizontal cell border, and per cell.
  const double delta_x = dx != 0.0 ? std::abs(1.0 / dx) : kInf;
  const double delta_y = dy != 0.0 ? std::abs(1.0 / dy) : kInf;
  double next_x = dx != 0.0 ? ((dx > 0 ? (cx + 1 - origin.x()) : (origin.x() - cx)) * delta_x) : kInf;
  double next_y = dy != 0.0 ? ((dy > 0 ? (cy + 1 - origin.y()) : (origin.y() - cy)) * delta_y) : kInf;
  double t_enter = 0.0;
  // A ray crosses at most |ex - cx| + |ey - cy| borders; the bound also guards rounding.
  const int max_steps = std::abs(ex - cx) + std::abs(ey - cy);
  for (int i = 0; i < max_steps; ++i) {
    const double t_exit = std::min({next_x, next_y, 1.0});
    if (cx >= 0 && cy >= 0 && cx < width && cy < height) {
      // The ray is straight, so its lowest point inside the cell is at the entry or the exit.
      const double z = origin.z() + dz * (dz < 0.0 ? t_exit : t_enter);
      if (!visit(static_cast<std::size_t>(cy) * width + cx, z)) return;
    }
    if (next_x < next_y) {
      cx += step_x;
      t_enter = next_x;
      next_x += delta_x;
    } else {
      cy += step_y;
      t_enter = next_y;
      next_y += delta_y;
    }
    if (cx == ex && cy == ey) break;
  }
}

}  // namespace mapstation::mapping::detail
