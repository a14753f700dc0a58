#pragma once
// What an edit changed, cell by cell, so undo and redo cost as much as the edit itself and
// never a copy of the whole map (a 0.05 m warehouse map has tens of millions of cells).
#include <cstdint>
#include <string>
#include <vector>

#include "mapstation/geometry/occupancy_grid.hpp"
#include "mapstation/mapping/nogo_mask.hpp"

namespace mapstation::mapping {

// The edited document: the occupancy grid and its no-go layer (same size; an empty mask is
// created on the first no-go edit).
struct GridLayers {
  geometry::OccupancyGrid grid;
  NoGoMask nogo;

  // The mask sized like the grid (all allowed) when it is still empty.
  void ensureMask();
};

struct CellChange {
  std::uint32_t index = 0;  // y * width + x
  geometry::Occupancy before = geometry::Occupancy::Unknown, after = geometry::Occupancy::Unknown;
};

struct MaskChange {
  std::uint32_t index = 0;
  std::uint8_t before = 0, after = 0;  // 1 = no-go
};

struct GridDiff {
  std::string label;  // e.g. "paint obstacle", "keep largest free region"
  std::vector<CellChange> cells;
  std::vector<MaskChange> mask;

  bool empty() const { return cells.empty() && mask.empty(); }
  std::size_t size() const { return cells.size() + mask.size(); }
};

// Sets every changed cell to `after` (apply) or `before` (revert). Throws std::invalid_argument
// when an index is outside the layers or a cell does not hold the value the diff expects (the
// diff was made for another state), leaving the layers untouched.
void applyDiff(GridLayers& layers, const GridDiff& diff);
void revertDiff(GridLayers& layers, const GridDiff& diff);

}  // namespace mapstation::mapping
