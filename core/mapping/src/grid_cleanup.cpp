// Whole-map clean-up edits: morphological opening/closing, speck removal, free-region pruning.
#include <algorithm>
#include <stdexcept>
#include <vector>

#include "mapstation/mapping/grid_edits.hpp"

namespace mapstation::mapping {

using geometry::Occupancy;
using geometry::OccupancyGrid;

namespace {

// Summed-area table of a 0/1 layer: any window count in O(1), so erosion and dilation cost
// O(cells) whatever the radius.
class WindowCounter {
 public:
  WindowCounter(const std::vector<std::uint8_t>& layer, int w, int h) : w_(w), h_(h), sum_((w + 1) * static_cast<std::size_t>(h + 1), 0) {
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        sum_[at(x + 1, y + 1)] = layer[static_cast<std::size_t>(y) * w + x] + sum_[at(x, y + 1)] + sum_[at(x + 1, y)] - sum_[at(x, y)];
      }
    }
  }
  // Count and clipped area of the (2r+1)^2 window around (x, y).
  void window(int x, int y, int r, int& count, int& area) const {
    const int x0 = std::max(0, x - r), x1 = std::min(w_, x + r + 1), y0 = std::max(0, y - r), y1 = std::min(h_, y + r + 1);
    count = sum_[at(x1, y1)] - sum_[at(x0, y1)] - sum_[at(x1, y0)] + sum_[at(x0, y0)];
    area = (x1 - x0) * (y1 - y0);
  }

 private:
  std::size_t at(int x, int y) const { return static_cast<std::size_t>(y) * (w_ + 1) + x; }
  int w_, h_;
  std::vector<int> sum_;
};

// Erosion (all of the window set) or dilation (any of it set). Cells outside the grid are
// neutral: they neither erode the border nor dilate into it.
std::vector<std::uint8_t> morph(const std::vector<std::uint8_t>& layer, int w, int h, int r, bool erode) {
  const WindowCounter counter(layer, w, h);
  std::vector<std::uint8_t> out(layer.size(), 0);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      int count = 0, area = 0;
      counter.window(x, y, r, count, area);
      out[static_cast<std::size_t>(y) * w + x] = erode ? (count == area) : (count > 0);
    }
  }
  return out;
}

std::vector<std::uint8_t> occupiedLayer(const OccupancyGrid& g) {
  std::vector<std::uint8_t> layer(g.cells.size());
  for (std::size_t i = 0; i < layer.size(); ++i) layer[i] = g.cells[i] == Occupancy::Occupied;
  return layer;
}

// Opening (erode, then dilate) or closing (dilate, then erode) of the occupied cells; every cell
// whose occupied state flips becomes free (opening) or occupied (closing).
GridDiff morphObstacles(const GridLayers& layers, int radius_cells, bool open) {
  const char* name = open ? "open obstacles" : "close obstacles";
  if (radius_cells < 1) throw std::invalid_argument(std::string(name) + ": the radius must be at least 1 cell");
  const OccupancyGrid& g = layers.grid;
  const auto occupied = occupiedLayer(g);
  const auto result = morph(morph(occupied, g.width, g.height, radius_cells, open), g.width, g.height, radius_cells, !open);
  GridDiff diff;
  diff.label = std::string(name) + " (" + std::to_string(radius_cells) + " cells)";
  const Occupancy now = open ? Occupancy::Free : Occupancy::Occupied;
  for (std::size_t i = 0; i < occupied.size(); ++i) {
    if (occupied[i] != result[i]) diff.cells.push_back({static_cast<std::uint32_t>(i), g.cells[i], now});
  }
  return diff;
}

}  // namespace

GridDiff openObstacles(const GridLayers& layers, int radius_cells) { return morphObstacles(layers, radius_cells, true); }
GridDiff closeObstacles(const GridLayers& layers, int radius_cells) { return morphObstacles(layers, radius_cells, false); }

GridDiff removeSpecks(const GridLayers& layers, int max_cells) {
  if (max_cells < 1) throw std::invalid_argument("remove specks: max_cells must be at least 1");
  const OccupancyGrid& g = layers.grid;
  const int w = g.width, h = g.height;
  std::vector<std::uint8_t> seen(g.cells.size(), 0);
  std::vector<std::uint32_t> component, stack;
  GridDiff diff;
  diff.label = "remove specks (<= " + std::to_string(max_cells) + " cells)";
  for (std::size_t start = 0; start < g.cells.size(); ++start) {
    if (seen[start] || g.cells[start] == Occupancy::Free) continue;
    // Flood the 8-connected non-free group; it is a speck when small and every cell around it
    // is free (touching the border or unknown/occupied surroundings means it is not an island).
    component.clear();
    stack.assign(1, static_cast<std::uint32_t>(start));
    seen[start] = 1;
    bool island = true;
    while (!stack.empty()) {
      const std::uint32_t c = stack.back();
      stack.pop_back();
      if (component.size() <= static_cast<std::size_t>(max_cells)) component.push_back(c);
      else island = false;  // too big: keep flooding only to mark it seen
      const int x = static_cast<int>(c % w), y = static_cast<int>(c / w);
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          if (!dx && !dy) continue;
          const int nx = x + dx, ny = y + dy;
          if (nx < 0 || ny < 0 || nx >= w || ny >= h) {
            island = false;
            continue;
          }
          const std::size_t n = static_cast<std::size_t>(ny) * w + nx;
          if (g.cells[n] == Occupancy::Free || seen[n]) continue;
          seen[n] = 1;
          stack.push_back(static_cast<std::uint32_t>(n));
        }
      }
    }
    if (island && component.size() <= static_cast<std::size_t>(max_cells)) {
      for (std::uint32_t c : component) diff.cells.push_back({c, g.cells[c], Occupancy::Free});
    }
  }
  std::sort(diff.cells.begin(), diff.cells.end(), [](const CellChange& a, const CellChange& b) { return a.index < b.index; });
  return diff;
}

GridDiff keepLargestFreeRegion(const GridLayers& layers, const std::optional<Eigen::Vector2d>& keep_point) {
  const OccupancyGrid& g = layers.grid;
  const int w = g.width, h = g.height;
  std::vector<std::int32_t> label(g.cells.size(), -1);
  std::vector<std::size_t> sizes;
  std::vector<std::uint32_t> stack;
  for (std::size_t start = 0; start < g.cells.size(); ++start) {
    if (label[start] >= 0 || g.cells[start] != Occupancy::Free) continue;
    const auto id = static_cast<std::int32_t>(sizes.size());
    sizes.push_back(0);
    stack.assign(1, static_cast<std::uint32_t>(start));
    label[start] = id;
    while (!stack.empty()) {
      const std::uint32_t c = stack.back();
      stack.pop_back();
      ++sizes[id];
      const int x = static_cast<int>(c % w), y = static_cast<int>(c / w);
      const int nb[4][2] = {{x + 1, y}, {x - 1, y}, {x, y + 1}, {x, y - 1}};
      for (const auto& p : nb) {
        if (p[0] < 0 || p[1] < 0 || p[0] >= w || p[1] >= h) continue;
        const std::size_t n = static_cast<std::size_t>(p[1]) * w + p[0];
        if (label[n] >= 0 || g.cells[n] != Occupancy::Free) continue;
        label[n] = id;
        stack.push_back(static_cast<std::uint32_t>(n));
      }
    }
  }
  GridDiff diff;
  diff.label = keep_point ? "keep the free region at the point" : "keep the largest free region";
  if (sizes.empty()) return diff;
  std::int32_t keep = static_cast<std::int32_t>(std::max_element(sizes.begin(), sizes.end()) - sizes.begin());
  if (keep_point) {
    const Eigen::Vector2i cell = cellOf(g, *keep_point);
    if (!g.inside(cell.x(), cell.y()) || g.at(cell.x(), cell.y()) != Occupancy::Free) {
      throw std::invalid_argument("keep free region: the point is not in a free cell");
    }
    keep = label[static_cast<std::size_t>(cell.y()) * w + cell.x()];
  }
  for (std::size_t i = 0; i < label.size(); ++i) {
    if (label[i] >= 0 && label[i] != keep) diff.cells.push_back({static_cast<std::uint32_t>(i), Occupancy::Free, Occupancy::Unknown});
  }
  return diff;
}

}  // namespace mapstation::mapping
