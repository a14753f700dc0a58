#pragma once
// The grid map as an undoable part of the session. The map the session names (grid_map) is read
// once into a GridDocument; every operator edit of it is one GridDiff wrapped in a
// session::Command, so grid edits share the session's single undo history with loop edits and
// pipeline steps. The document is what the GUI shows and what saving writes back.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>

#include "mapstation/mapping/grid_diff.hpp"
#include "mapstation/mapping/grid_edits.hpp"
#include "mapstation/session/command.hpp"

namespace mapstation::mapping {

struct GridDocument {
  std::string grid_map;           // the session.grid_map it was read for
  GridLayers layers;              // the edited grid and its no-go mask
  geometry::OccupancyGrid base;   // the grid as opened: what the restore eraser brings back
  std::uint64_t version = 0;      // bumped on every change (views refresh on it)
  bool modified = false;          // changed since opened or last written
};

// Reads `yaml` (io::readGridMap) and its no-go mask if present.
std::shared_ptr<GridDocument> loadGridDocument(const std::filesystem::path& yaml, const std::string& grid_map);
// Writes the layers as GridEditor::save does (YAML + PGM, and the mask when it has a no-go cell
// or a mask file exists), each file atomically. Clears `modified` unless `keep_modified` (a copy
// written elsewhere, e.g. an autosave, leaves the document unsaved).
void writeGridDocument(GridDocument& document, const std::filesystem::path& yaml, bool keep_modified = false);

// One edit of `document`: apply() applies the diff, revert() reverts it exactly; both bump
// session.revisions.grid and document->version. apply() throws std::invalid_argument, changing
// nothing, when the session names another grid map than the document or the diff does not fit.
std::unique_ptr<session::Command> makeGridEditCommand(std::shared_ptr<GridDocument> document, GridDiff diff);

// The restore eraser: the cells of a brush stroke (as paintStroke picks them) set back to their
// value in `base` (same size as the layers' grid, else nothing changes).
GridDiff restoreStroke(const GridLayers& layers, const geometry::OccupancyGrid& base, const Polygon2& path, double radius);

// Every cell and mask cell that differs from `from` to `to` (same size, else std::invalid_argument);
// an empty mask counts as all allowed.
GridDiff diffLayers(const GridLayers& from, const GridLayers& to, std::string label);

}  // namespace mapstation::mapping
