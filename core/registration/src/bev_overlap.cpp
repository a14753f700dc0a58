// Bird's-eye structure cells and their translation search (see bev_overlap.hpp).
#include "bev_overlap.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>

namespace mapstation::registration::detail {

std::vector<Eigen::Vector2f> structureCells(const std::vector<Eigen::Vector3d>& levelled, double floor_z,
                                            double min_height, double max_height, double max_radius, double cell) {
  std::vector<std::pair<std::int32_t, std::int32_t>> keys;
  keys.reserve(levelled.size());
  for (const auto& p : levelled) {
    if (!p.allFinite()) continue;
    const double h = p.z() - floor_z;
    if (h < min_height || h > max_height || std::hypot(p.x(), p.y()) >= max_radius) continue;
    keys.emplace_back(static_cast<std::int32_t>(std::floor(p.x() / cell)),
                      static_cast<std::int32_t>(std::floor(p.y() / cell)));
  }
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  std::vector<Eigen::Vector2f> cells;
  cells.reserve(keys.size());
  for (const auto& [x, y] : keys) {
    cells.emplace_back(static_cast<float>((x + 0.5) * cell), static_cast<float>((y + 0.5) * cell));
  }
  return cells;
}

BevAlignment alignCells(const std::vector<Eigen::Vector2f>& earlier, const std::vector<Eigen::Vector2f>& later,
                        double yaw, double cell, double search_radius) {
  BevAlignment best;
  if (earlier.empty() || later.empty() || !(cell > 0.0)) return best;
  const int reach = static_cast<int>(std::ceil(search_radius / cell));

  // The earlier cells as a dense bitmap with a one-cell margin. No dilation: with walls along
  // the path, a dilated map lets almost any place reach a high overlap.
  auto index = [cell](double v) { return static_cast<int>(std::floor(v / cell)); };
  int x0 = index(earlier[0].x()), x1 = x0, y0 = index(earlier[0].y()), y1 = y0;
  for (const auto& c : earlier) {
    x0 = std::min(x0, index(c.x()));
    x1 = std::max(x1, index(c.x()));
    y0 = std::min(y0, index(c.y()));
    y1 = std::max(y1, index(c.y()));
  }
  x0 -= 1;
  y0 -= 1;
  const int w = x1 - x0 + 2, h = y1 - y0 + 2;
  std::vector<std::uint8_t> map(static_cast<std::size_t>(w) * static_cast<std::size_t>(h), 0);
  for (const auto& c : earlier) {
    const int cx = index(c.x()) - x0, cy = index(c.y()) - y0;
    map[static_cast<std::size_t>(cy * w + cx)] = 1;
  }

  // The later cells turned by the yaw, in the bitmap's cell coordinates.
  const double c = std::cos(yaw), s = std::sin(yaw);
  std::vector<std::pair<int, int>> turned;
  turned.reserve(later.size());
  for (const auto& p : later) {
    turned.emplace_back(index(c * p.x() - s * p.y()) - x0, index(s * p.x() + c * p.y()) - y0);
  }

  // Offsets nearest first (ties of overlap keep the smallest offset).
  std::vector<std::pair<int, int>> offsets;
  for (int dy = -reach; dy <= reach; ++dy) {
    for (int dx = -reach; dx <= reach; ++dx) {
      if (dx * dx + dy * dy <= reach * reach) offsets.emplace_back(dx, dy);
    }
  }
  std::stable_sort(offsets.begin(), offsets.end(), [](const auto& a, const auto& b) {
    return a.first * a.first + a.second * a.second < b.first * b.first + b.second * b.second;
  });
  std::size_t best_hits = 0;
  for (const auto& [dx, dy] : offsets) {
    std::size_t hits = 0;
    for (const auto& [tx, ty] : turned) {
      const int x = tx + dx, y = ty + dy;
      if (x >= 0 && y >= 0 && x < w && y < h && map[static_cast<std::size_t>(y * w + x)]) ++hits;
    }
    if (hits > best_hits) {
      best_hits = hits;
      best.translation = Eigen::Vector2d(dx * cell, dy * cell);
    }
  }
  best.overlap = static_cast<double>(best_hits) / static_cast<double>(later.size());
  return best;
}

}  // namespace mapstation::registration::detail
