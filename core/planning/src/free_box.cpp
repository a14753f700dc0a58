#include "free_box.hpp"

#include <algorithm>
#include <cmath>

namespace mapstation::planning {

namespace {

template <class T>
std::vector<T> cropCells(const std::vector<T>& cells, int width, const GridBox& box) {
  std::vector<T> out(static_cast<std::size_t>(box.w) * box.h);
  for (int y = 0; y < box.h; ++y) {
    const auto from = cells.begin() + static_cast<long>(static_cast<std::size_t>(y + box.y0) * width + box.x0);
    std::copy(from, from + box.w, out.begin() + static_cast<long>(static_cast<std::size_t>(y) * box.w));
  }
  return out;
}

Mask cropMaskOf(const Mask& m, const GridBox& box) {
  Mask out;
  out.width = box.w, out.height = box.h;
  out.v = cropCells(m.v, m.width, box);
  return out;
}

}  // namespace

GridBox freeBox(const geometry::OccupancyGrid& map, const std::vector<std::uint8_t>& nogo) {
  int x0 = map.width, y0 = map.height, x1 = -1, y1 = -1;
  for (int y = 0; y < map.height; ++y) {
    for (int x = 0; x < map.width; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * map.width + x;
      if (map.cells[i] != geometry::Occupancy::Free || (!nogo.empty() && nogo[i])) continue;
      x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
    }
  }
  if (x1 < 0) return {0, 0, map.width, map.height};
  return {x0, y0, x1 - x0 + 1, y1 - y0 + 1};
}

geometry::OccupancyGrid cropGrid(const geometry::OccupancyGrid& map, const GridBox& box) {
  geometry::OccupancyGrid out(box.w, box.h, map.resolution);
  const double c = std::cos(map.origin_yaw), s = std::sin(map.origin_yaw);
  const double ox = box.x0 * map.resolution, oy = box.y0 * map.resolution;
  out.origin_x = map.origin_x + c * ox - s * oy, out.origin_y = map.origin_y + s * ox + c * oy;
  out.origin_yaw = map.origin_yaw;
  out.cells = cropCells(map.cells, map.width, box);
  return out;
}

std::vector<std::uint8_t> cropMask(const std::vector<std::uint8_t>& mask, int width, const GridBox& box) {
  if (mask.empty()) return {};
  return cropCells(mask, width, box);
}


GridBox reachableBox(const ConfigurationSpace& cs, int margin) {
  const Mask& r = cs.reachable;
  int x0 = r.width, y0 = r.height, x1 = -1, y1 = -1;
  for (int y = 0; y < r.height; ++y) {
    const std::uint8_t* row = r.v.data() + static_cast<std::size_t>(y) * r.width;
    for (int x = 0; x < r.width; ++x) {
      if (!row[x]) continue;
      x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
    }
  }
  if (x1 < 0) return {0, 0, r.width, r.height};
  x0 = std::max(0, x0 - margin), y0 = std::max(0, y0 - margin);
  x1 = std::min(r.width - 1, x1 + margin), y1 = std::min(r.height - 1, y1 + margin);
  return {x0, y0, x1 - x0 + 1, y1 - y0 + 1};
}

ConfigurationSpace cropConfigurationSpace(const ConfigurationSpace& cs, const GridBox& box) {
  ConfigurationSpace out;
  out.resolution = cs.resolution;
  out.radius = cs.radius;
  out.free = cropMaskOf(cs.free, box);
  out.cspace = cropMaskOf(cs.cspace, box);
  out.reachable = cropMaskOf(cs.reachable, box);
  out.clearance = cropCells(cs.clearance, cs.free.width, box);
  out.reachable_cells = out.reachable.count();
  out.cspace_cells = out.cspace.count();
  if (cs.start) out.start = *cs.start - Eigen::Vector2d(box.x0, box.y0) * cs.resolution;
  out.start_snapped = cs.start_snapped;
  return out;
}

std::vector<int> uncropLabels(const std::vector<int>& labels, const GridBox& box, int width, int height) {
  if (labels.empty()) return {};
  std::vector<int> out(static_cast<std::size_t>(width) * height, -1);
  for (int y = 0; y < box.h; ++y) {
    const auto from = labels.begin() + static_cast<long>(static_cast<std::size_t>(y) * box.w);
    std::copy(from, from + box.w, out.begin() + static_cast<long>(static_cast<std::size_t>(y + box.y0) * width + box.x0));
  }
  return out;
}

}  // namespace mapstation::planning
