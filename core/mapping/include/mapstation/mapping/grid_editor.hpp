#pragma once
// The grid being edited and its undo/redo history of diffs. The GUI's 2D editor turns mouse
// input into the edits of grid_edits.hpp and hands their diffs here; tests do the same.
#include <filesystem>
#include <string>
#include <vector>

#include "mapstation/mapping/grid_diff.hpp"

namespace mapstation::mapping {

class GridEditor {
 public:
  GridEditor() = default;
  explicit GridEditor(GridLayers layers) : layers_(std::move(layers)) {}

  // Reads the map (io::readGridMap, warnings into `warnings`) and its no-go mask if present.
  static GridEditor load(const std::filesystem::path& yaml, std::vector<std::string>* warnings = nullptr,
                         bool gray205_as_unknown = false);
  // Writes the grid (YAML + PGM) and, when it has any no-go cell or a mask file existed, the
  // mask; then marks the state clean.
  void save(const std::filesystem::path& yaml);

  const GridLayers& layers() const { return layers_; }

  // Applies the diff and pushes it (an empty diff is ignored and returns false); drops redo.
  bool apply(GridDiff diff);
  bool canUndo() const { return position_ > 0; }
  bool canRedo() const { return position_ < history_.size(); }
  void undo();  // nothing when !canUndo()
  void redo();
  std::string undoLabel() const { return canUndo() ? history_[position_ - 1].label : ""; }
  std::string redoLabel() const { return canRedo() ? history_[position_].label : ""; }
  std::size_t historySize() const { return history_.size(); }
  // Cells kept by the history (old and new values), the memory the undo costs.
  std::size_t historyCells() const;
  bool isClean() const { return clean_ == position_; }
  void markClean() { clean_ = position_; }

 private:
  GridLayers layers_;
  std::vector<GridDiff> history_;
  std::size_t position_ = 0;
  std::size_t clean_ = 0;  // SIZE_MAX when the clean state was dropped from the redo tail
};

}  // namespace mapstation::mapping
