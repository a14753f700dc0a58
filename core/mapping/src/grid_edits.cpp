// Brush, rectangle and polygon edits of the grid and of the no-go layer.
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <unordered_set>

#include "mapstation/mapping/grid_edits.hpp"

namespace mapstation::mapping {

using geometry::Occupancy;
using geometry::OccupancyGrid;

namespace {

// Map coordinates -> grid coordinates in cell units (cell (x, y) spans [x, x+1) x [y, y+1)).
Eigen::Vector2d toGrid(const OccupancyGrid& g, const Eigen::Vector2d& p) {
  const double c = std::cos(g.origin_yaw), s = std::sin(g.origin_yaw);
  const Eigen::Vector2d d = p - Eigen::Vector2d(g.origin_x, g.origin_y);
  return Eigen::Vector2d(c * d.x() + s * d.y(), -s * d.x() + c * d.y()) / g.resolution;
}

// Cell indices whose centres lie in the disc (grid units), plus the cell under the centre.
void discCells(const OccupancyGrid& g, const Eigen::Vector2d& center, double radius, std::vector<std::uint32_t>& out) {
  const int x0 = std::max(0, static_cast<int>(std::floor(center.x() - radius))), x1 = std::min(g.width - 1, static_cast<int>(std::floor(center.x() + radius)));
  const int y0 = std::max(0, static_cast<int>(std::floor(center.y() - radius))), y1 = std::min(g.height - 1, static_cast<int>(std::floor(center.y() + radius)));
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      if ((Eigen::Vector2d(x + 0.5, y + 0.5) - center).squaredNorm() <= radius * radius) {
        out.push_back(static_cast<std::uint32_t>(y) * g.width + x);
      }
    }
  }
  const int cx = static_cast<int>(std::floor(center.x())), cy = static_cast<int>(std::floor(center.y()));
  if (g.inside(cx, cy)) out.push_back(static_cast<std::uint32_t>(cy) * g.width + cx);
}

// Cells whose centres are inside the polygon (grid units, even-odd), by scanlines.
void polygonCells(const OccupancyGrid& g, const std::vector<Eigen::Vector2d>& poly, std::vector<std::uint32_t>& out) {
  if (poly.size() < 3) return;
  double ymin = poly[0].y(), ymax = ymin;
  for (const auto& p : poly) {
    ymin = std::min(ymin, p.y());
    ymax = std::max(ymax, p.y());
  }
  const int y0 = std::max(0, static_cast<int>(std::floor(ymin))), y1 = std::min(g.height - 1, static_cast<int>(std::ceil(ymax)));
  std::vector<double> xs;
  for (int y = y0; y <= y1; ++y) {
    const double yc = y + 0.5;
    xs.clear();
    for (std::size_t i = 0; i < poly.size(); ++i) {
      const Eigen::Vector2d& a = poly[i];
      const Eigen::Vector2d& b = poly[(i + 1) % poly.size()];
      // Half-open rule: an edge counts when yc is in [min y, max y), so vertices count once.
      if ((a.y() <= yc) != (b.y() <= yc)) xs.push_back(a.x() + (yc - a.y()) * (b.x() - a.x()) / (b.y() - a.y()));
    }
    std::sort(xs.begin(), xs.end());
    for (std::size_t i = 0; i + 1 < xs.size(); i += 2) {
      // Centres x + 0.5 in [xs[i], xs[i+1]].
      const int xa = std::max(0, static_cast<int>(std::ceil(xs[i] - 0.5)));
      const int xb = std::min(g.width - 1, static_cast<int>(std::floor(xs[i + 1] - 0.5)));
      for (int x = xa; x <= xb; ++x) out.push_back(static_cast<std::uint32_t>(y) * g.width + x);
    }
  }
}

void sortUnique(std::vector<std::uint32_t>& cells) {
  std::sort(cells.begin(), cells.end());
  cells.erase(std::unique(cells.begin(), cells.end()), cells.end());
}

GridDiff setCells(const GridLayers& layers, std::vector<std::uint32_t> cells, Occupancy value, std::string label) {
  sortUnique(cells);
  GridDiff diff;
  diff.label = std::move(label);
  for (std::uint32_t i : cells) {
    if (layers.grid.cells[i] != value) diff.cells.push_back({i, layers.grid.cells[i], value});
  }
  return diff;
}

GridDiff setMask(const GridLayers& layers, std::vector<std::uint32_t> cells, bool nogo, std::string label) {
  sortUnique(cells);
  GridDiff diff;
  diff.label = std::move(label);
  const std::uint8_t value = nogo ? 1 : 0;
  const bool has_mask = layers.nogo.nogo.size() == layers.grid.cells.size();
  for (std::uint32_t i : cells) {
    const std::uint8_t before = has_mask ? layers.nogo.nogo[i] : 0;
    if (before != value) diff.mask.push_back({i, before, value});
  }
  return diff;
}

const char* valueName(Occupancy value) {
  return value == Occupancy::Occupied ? "obstacle" : value == Occupancy::Free ? "free" : "unknown";
}

std::vector<Eigen::Vector2d> toGridPolygon(const OccupancyGrid& g, const Polygon2& polygon) {
  std::vector<Eigen::Vector2d> out;
  for (const auto& p : polygon) out.push_back(toGrid(g, p));
  return out;
}

}  // namespace

Eigen::Vector2d cellCenter(const OccupancyGrid& g, int x, int y) {
  const double c = std::cos(g.origin_yaw), s = std::sin(g.origin_yaw);
  const double lx = (x + 0.5) * g.resolution, ly = (y + 0.5) * g.resolution;
  return Eigen::Vector2d(g.origin_x + c * lx - s * ly, g.origin_y + s * lx + c * ly);
}

Eigen::Vector2i cellOf(const OccupancyGrid& g, const Eigen::Vector2d& point) {
  const Eigen::Vector2d q = toGrid(g, point);
  return Eigen::Vector2i(static_cast<int>(std::floor(q.x())), static_cast<int>(std::floor(q.y())));
}

GridDiff paintDisc(const GridLayers& layers, const Eigen::Vector2d& center, double radius, Occupancy value) {
  return paintStroke(layers, {center}, radius, value);
}

GridDiff paintStroke(const GridLayers& layers, const Polygon2& path, double radius, Occupancy value) {
  const OccupancyGrid& g = layers.grid;
  std::vector<std::uint32_t> cells;
  const double r = std::max(0.0, radius) / g.resolution;
  for (std::size_t i = 0; i < path.size(); ++i) {
    const Eigen::Vector2d a = toGrid(g, path[i]);
    const Eigen::Vector2d b = i + 1 < path.size() ? toGrid(g, path[i + 1]) : a;
    // Discs every half cell along the segment, so a fast mouse drag leaves no gaps.
    const int steps = std::max(1, static_cast<int>(std::ceil((b - a).norm() * 2.0)));
    for (int k = 0; k <= steps; ++k) discCells(g, a + (b - a) * (static_cast<double>(k) / steps), r, cells);
  }
  return setCells(layers, std::move(cells), value, std::string("paint ") + valueName(value));
}

GridDiff fillRectangle(const GridLayers& layers, const Eigen::Vector2d& a, const Eigen::Vector2d& b, Occupancy value) {
  GridDiff diff = fillPolygon(layers, {a, {b.x(), a.y()}, b, {a.x(), b.y()}}, value);
  diff.label = std::string("rectangle ") + valueName(value);
  return diff;
}

GridDiff fillPolygon(const GridLayers& layers, const Polygon2& polygon, Occupancy value) {
  std::vector<std::uint32_t> cells;
  polygonCells(layers.grid, toGridPolygon(layers.grid, polygon), cells);
  return setCells(layers, std::move(cells), value, std::string("polygon ") + valueName(value));
}

GridDiff paintNoGoDisc(const GridLayers& layers, const Eigen::Vector2d& center, double radius, bool nogo) {
  std::vector<std::uint32_t> cells;
  discCells(layers.grid, toGrid(layers.grid, center), std::max(0.0, radius) / layers.grid.resolution, cells);
  return setMask(layers, std::move(cells), nogo, nogo ? "paint no-go" : "erase no-go");
}

GridDiff fillNoGoPolygon(const GridLayers& layers, const Polygon2& polygon, bool nogo) {
  std::vector<std::uint32_t> cells;
  polygonCells(layers.grid, toGridPolygon(layers.grid, polygon), cells);
  return setMask(layers, std::move(cells), nogo, nogo ? "no-go polygon" : "erase no-go polygon");
}

GridDiff restoreStroke(const GridLayers& layers, const geometry::OccupancyGrid& base, const Polygon2& path, double radius) {
  GridDiff diff;
  diff.label = "restore";
  const auto& g = layers.grid;
  if (base.width != g.width || base.height != g.height || base.cells.size() != g.cells.size()) return diff;
  // paintStroke lists the stroke's cells that differ from the value painted; no cell holds both
  // Occupied and Free, so the two lists together cover the whole stroke.
  std::unordered_set<std::uint32_t> seen;
  for (Occupancy probe : {Occupancy::Occupied, Occupancy::Free}) {
    for (const CellChange& c : paintStroke(layers, path, radius, probe).cells) {
      if (!seen.insert(c.index).second) continue;
      if (g.cells[c.index] != base.cells[c.index]) diff.cells.push_back({c.index, g.cells[c.index], base.cells[c.index]});
    }
  }
  std::sort(diff.cells.begin(), diff.cells.end(), [](const CellChange& a, const CellChange& b) { return a.index < b.index; });
  return diff;
}

GridDiff diffLayers(const GridLayers& from, const GridLayers& to, std::string label) {
  if (from.grid.width != to.grid.width || from.grid.height != to.grid.height || from.grid.cells.size() != to.grid.cells.size()) {
    throw std::invalid_argument("the grids differ in size (" + std::to_string(from.grid.width) + "x" + std::to_string(from.grid.height) +
                                " vs " + std::to_string(to.grid.width) + "x" + std::to_string(to.grid.height) + ")");
  }
  GridDiff diff;
  diff.label = std::move(label);
  for (std::size_t i = 0; i < from.grid.cells.size(); ++i) {
    if (from.grid.cells[i] != to.grid.cells[i]) diff.cells.push_back({static_cast<std::uint32_t>(i), from.grid.cells[i], to.grid.cells[i]});
  }
  auto maskAt = [](const GridLayers& l, std::size_t i) -> std::uint8_t { return i < l.nogo.nogo.size() ? l.nogo.nogo[i] : 0; };
  for (std::size_t i = 0; i < from.grid.cells.size(); ++i) {
    const std::uint8_t a = maskAt(from, i), b = maskAt(to, i);
    if (a != b) diff.mask.push_back({static_cast<std::uint32_t>(i), a, b});
  }
  return diff;
}

}  // namespace mapstation::mapping
