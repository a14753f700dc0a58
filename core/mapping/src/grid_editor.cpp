#include "mapstation/mapping/grid_editor.hpp"

#include <cstdint>
#include <limits>

#include "mapstation/io/grid_map_io.hpp"

namespace mapstation::mapping {

GridEditor GridEditor::load(const std::filesystem::path& yaml, std::vector<std::string>* warnings,
                            bool gray205_as_unknown) {
  io::ReadReport report;
  io::GridLoadOptions options;
  options.gray205_as_unknown = gray205_as_unknown;
  GridLayers layers;
  layers.grid = io::readGridMap(yaml, &report, options);
  if (warnings) *warnings = report.warnings;
  if (auto mask = readNoGoMaskFor(yaml, layers.grid.width, layers.grid.height)) layers.nogo = std::move(*mask);
  return GridEditor(std::move(layers));
}

void GridEditor::save(const std::filesystem::path& yaml) {
  io::writeGridMap(yaml, layers_.grid);
  std::error_code ec;
  // A mask file from an earlier save is rewritten even when now empty: left alone, it would
  // bring back zones the operator erased.
  if (layers_.nogo.count() > 0 || std::filesystem::exists(noGoMaskPathFor(yaml), ec)) {
    writeNoGoMaskFor(yaml, layers_.nogo.nogo.empty() ? NoGoMask(layers_.grid.width, layers_.grid.height) : layers_.nogo);
  }
  markClean();
}

bool GridEditor::apply(GridDiff diff) {
  if (diff.empty()) return false;
  applyDiff(layers_, diff);  // throws without changing anything when the diff does not fit
  history_.resize(position_);
  if (clean_ > position_) clean_ = std::numeric_limits<std::size_t>::max();  // the clean state is gone
  history_.push_back(std::move(diff));
  ++position_;
  return true;
}

void GridEditor::undo() {
  if (!canUndo()) return;
  revertDiff(layers_, history_[position_ - 1]);
  --position_;
}

void GridEditor::redo() {
  if (!canRedo()) return;
  applyDiff(layers_, history_[position_]);
  ++position_;
}

std::size_t GridEditor::historyCells() const {
  std::size_t n = 0;
  for (const GridDiff& d : history_) n += d.size();
  return n;
}

}  // namespace mapstation::mapping
