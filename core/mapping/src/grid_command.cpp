#include "mapstation/mapping/grid_command.hpp"

#include <algorithm>
#include <stdexcept>
#include <system_error>
#include <unordered_set>

#include "mapstation/io/grid_map_io.hpp"

namespace mapstation::mapping {
namespace {

using geometry::Occupancy;

class GridEditCommand : public session::Command {
 public:
  GridEditCommand(std::shared_ptr<GridDocument> document, GridDiff diff)
      : document_(std::move(document)), diff_(std::move(diff)) {
    if (!document_) throw std::invalid_argument("a grid edit needs a grid document");
  }

  void apply(session::Session& session) override { run(session, true); }
  void revert(session::Session& session) override { run(session, false); }
  std::string label() const override { return diff_.label.empty() ? "grid edit" : diff_.label; }

 private:
  void run(session::Session& session, bool forward) {
    if (session.grid_map != document_->grid_map) {
      throw std::invalid_argument("grid edit '" + label() + "' was made on " + document_->grid_map +
                                  ", the session now names " + (session.grid_map.empty() ? "no grid" : session.grid_map));
    }
    if (forward) {
      applyDiff(document_->layers, diff_);  // checks everything before changing anything
    } else {
      revertDiff(document_->layers, diff_);
    }
    ++document_->version;
    document_->modified = true;
    ++session.revisions.grid;
  }

  std::shared_ptr<GridDocument> document_;
  GridDiff diff_;
};

}  // namespace

std::shared_ptr<GridDocument> loadGridDocument(const std::filesystem::path& yaml, const std::string& grid_map) {
  auto doc = std::make_shared<GridDocument>();
  doc->grid_map = grid_map;
  doc->layers.grid = io::readGridMap(yaml);
  if (auto mask = readNoGoMaskFor(yaml, doc->layers.grid.width, doc->layers.grid.height)) doc->layers.nogo = std::move(*mask);
  doc->base = doc->layers.grid;
  return doc;
}

void writeGridDocument(GridDocument& document, const std::filesystem::path& yaml, bool keep_modified) {
  const GridLayers& l = document.layers;
  io::writeGridMap(yaml, l.grid);
  std::error_code ec;
  // An existing mask is rewritten even when now empty, or erased zones would come back.
  if (l.nogo.count() > 0 || std::filesystem::exists(noGoMaskPathFor(yaml), ec)) {
    writeNoGoMaskFor(yaml, l.nogo.nogo.empty() ? NoGoMask(l.grid.width, l.grid.height) : l.nogo);
  }
  if (!keep_modified) document.modified = false;
}

std::unique_ptr<session::Command> makeGridEditCommand(std::shared_ptr<GridDocument> document, GridDiff diff) {
  return std::make_unique<GridEditCommand>(std::move(document), std::move(diff));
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
