#include "mapstation/mapping/grid_diff.hpp"

#include <stdexcept>

namespace mapstation::mapping {
namespace {

// Checks the whole diff before touching anything, so a mismatch leaves the layers intact.
void check(const GridLayers& layers, const GridDiff& diff, bool forward) {
  for (const CellChange& c : diff.cells) {
    if (c.index >= layers.grid.cells.size()) {
      throw std::invalid_argument("grid edit '" + diff.label + "' names a cell outside the grid");
    }
    if (layers.grid.cells[c.index] != (forward ? c.before : c.after)) {
      throw std::invalid_argument("grid edit '" + diff.label + "' does not fit the grid's current state");
    }
  }
  if (diff.mask.empty()) return;
  if (layers.nogo.nogo.size() != layers.grid.cells.size()) {
    throw std::invalid_argument("grid edit '" + diff.label + "' changes a no-go mask that does not match the grid");
  }
  for (const MaskChange& c : diff.mask) {
    if (c.index >= layers.nogo.nogo.size()) {
      throw std::invalid_argument("grid edit '" + diff.label + "' names a mask cell outside the grid");
    }
    if (layers.nogo.nogo[c.index] != (forward ? c.before : c.after)) {
      throw std::invalid_argument("grid edit '" + diff.label + "' does not fit the no-go mask's current state");
    }
  }
}

void run(GridLayers& layers, const GridDiff& diff, bool forward) {
  if (!diff.mask.empty()) layers.ensureMask();
  check(layers, diff, forward);
  for (const CellChange& c : diff.cells) layers.grid.cells[c.index] = forward ? c.after : c.before;
  for (const MaskChange& c : diff.mask) layers.nogo.nogo[c.index] = forward ? c.after : c.before;
}

}  // namespace

void GridLayers::ensureMask() {
  if (nogo.nogo.empty()) nogo = NoGoMask(grid.width, grid.height);
}

void applyDiff(GridLayers& layers, const GridDiff& diff) { run(layers, diff, true); }
void revertDiff(GridLayers& layers, const GridDiff& diff) { run(layers, diff, false); }

}  // namespace mapstation::mapping
