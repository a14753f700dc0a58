// Grid edits as session Commands: one undo history with the rest of the session, exact revert,
// revisions bumped, refused on another map; the restore eraser and the layer diff.
#include <gtest/gtest.h>

#include <filesystem>

#include "mapstation/io/grid_map_io.hpp"
#include "mapstation/mapping/grid_command.hpp"
#include "test_data.hpp"

namespace mapstation::mapping {
namespace {

using geometry::Occupancy;

std::shared_ptr<GridDocument> smallDocument() {
  auto doc = std::make_shared<GridDocument>();
  doc->grid_map = "map/grid.yaml";
  doc->layers.grid = geometry::OccupancyGrid(40, 30, 0.1, Occupancy::Free);
  for (int x = 0; x < 40; ++x) doc->layers.grid.at(x, 0) = Occupancy::Occupied;
  doc->layers.grid.at(5, 5) = Occupancy::Unknown;
  doc->base = doc->layers.grid;
  return doc;
}

session::Session sessionFor(const GridDocument& doc) {
  session::Session s;
  s.grid_map = doc.grid_map;
  return s;
}

TEST(GridCommand, StrokeIsOneUndoThatRevertsEveryCellExactly) {
  auto doc = smallDocument();
  session::Session s = sessionFor(*doc);
  session::CommandStack stack;
  const auto before = doc->layers.grid.cells;
  GridDiff diff = paintStroke(doc->layers, {{0.5, 0.5}, {2.5, 1.5}}, 0.25, Occupancy::Occupied);
  const std::size_t changed = diff.cells.size();
  ASSERT_GT(changed, 10u);
  stack.push(s, makeGridEditCommand(doc, std::move(diff)));
  EXPECT_EQ(stack.size(), 1u);
  EXPECT_EQ(s.revisions.grid, 1u);
  EXPECT_TRUE(doc->modified);
  std::size_t differing = 0;
  for (std::size_t i = 0; i < before.size(); ++i) differing += before[i] != doc->layers.grid.cells[i];
  EXPECT_EQ(differing, changed);
  EXPECT_EQ(stack.undoLabel(), "paint obstacle");

  stack.undo(s);
  EXPECT_EQ(doc->layers.grid.cells, before);
  EXPECT_EQ(s.revisions.grid, 2u);
  stack.redo(s);
  differing = 0;
  for (std::size_t i = 0; i < before.size(); ++i) differing += before[i] != doc->layers.grid.cells[i];
  EXPECT_EQ(differing, changed);
  EXPECT_EQ(s.revisions.grid, 3u);
}

TEST(GridCommand, NoGoPolygonSetsTheMaskAndUndoClearsIt) {
  auto doc = smallDocument();
  session::Session s = sessionFor(*doc);
  session::CommandStack stack;
  stack.push(s, makeGridEditCommand(doc, fillNoGoPolygon(doc->layers, {{1.0, 1.0}, {2.0, 1.0}, {2.0, 2.0}, {1.0, 2.0}}, true)));
  EXPECT_EQ(doc->layers.nogo.count(), 100u);  // 10 x 10 cell centres inside the 1 m square
  EXPECT_TRUE(doc->layers.nogo.isNoGo(15, 15));
  stack.undo(s);
  EXPECT_EQ(doc->layers.nogo.count(), 0u);
}

TEST(GridCommand, RefusedWhenTheSessionNamesAnotherMapOrTheCellsMoved) {
  auto doc = smallDocument();
  session::Session s = sessionFor(*doc);
  s.grid_map = "other.yaml";
  session::CommandStack stack;
  EXPECT_THROW(stack.push(s, makeGridEditCommand(doc, paintDisc(doc->layers, {1, 1}, 0.2, Occupancy::Occupied))),
               std::invalid_argument);
  EXPECT_EQ(stack.size(), 0u);
  EXPECT_EQ(s.revisions.grid, 0u);

  s.grid_map = doc->grid_map;
  GridDiff diff = paintDisc(doc->layers, {1, 1}, 0.2, Occupancy::Occupied);
  doc->layers.grid.at(10, 10) = Occupancy::Unknown;  // the state the diff was made for is gone
  const auto now = doc->layers.grid.cells;
  EXPECT_THROW(stack.push(s, makeGridEditCommand(doc, std::move(diff))), std::invalid_argument);
  EXPECT_EQ(doc->layers.grid.cells, now);
}

TEST(GridCommand, RestoreStrokeBringsBackTheOpenedValues) {
  auto doc = smallDocument();
  session::Session s = sessionFor(*doc);
  session::CommandStack stack;
  stack.push(s, makeGridEditCommand(doc, paintStroke(doc->layers, {{0.2, 0.05}, {1.5, 0.05}}, 0.3, Occupancy::Unknown)));
  stack.push(s, makeGridEditCommand(doc, restoreStroke(doc->layers, doc->base, {{0.2, 0.05}, {1.5, 0.05}}, 0.3)));
  EXPECT_EQ(doc->layers.grid.cells, doc->base.cells);
  EXPECT_TRUE(restoreStroke(doc->layers, doc->base, {{0.2, 0.05}}, 0.3).empty());
  stack.undo(s);
  EXPECT_NE(doc->layers.grid.cells, doc->base.cells);
}

TEST(GridCommand, DiffLayersTakesOneStateToTheOther) {
  auto doc = smallDocument();
  GridLayers target = doc->layers;
  target.grid.at(3, 3) = Occupancy::Occupied;
  target.ensureMask();
  target.nogo.nogo[7] = 1;
  const GridDiff diff = diffLayers(doc->layers, target, "recover");
  EXPECT_EQ(diff.cells.size(), 1u);
  EXPECT_EQ(diff.mask.size(), 1u);
  applyDiff(doc->layers, diff);
  EXPECT_EQ(doc->layers.grid.cells, target.grid.cells);
  EXPECT_EQ(doc->layers.nogo.nogo, target.nogo.nogo);
  GridLayers other;
  other.grid = geometry::OccupancyGrid(3, 3, 0.1);
  EXPECT_THROW(diffLayers(doc->layers, other, "x"), std::invalid_argument);
}

TEST(GridCommand, WriteAndLoadRoundTripWithTheMask) {
  const auto dir = test::freshTempDir("grid_command_roundtrip");
  auto doc = smallDocument();
  session::Session s = sessionFor(*doc);
  session::CommandStack stack;
  stack.push(s, makeGridEditCommand(doc, paintDisc(doc->layers, {2.0, 2.0}, 0.3, Occupancy::Occupied)));
  stack.push(s, makeGridEditCommand(doc, paintNoGoDisc(doc->layers, {3.0, 1.0}, 0.3, true)));
  const auto yaml = dir / "map" / "grid.yaml";
  std::filesystem::create_directories(yaml.parent_path());
  writeGridDocument(*doc, yaml);
  EXPECT_FALSE(doc->modified);
  EXPECT_TRUE(std::filesystem::exists(noGoMaskPathFor(yaml)));
  const auto back = loadGridDocument(yaml, doc->grid_map);
  EXPECT_EQ(back->layers.grid.cells, doc->layers.grid.cells);
  EXPECT_EQ(back->layers.nogo.nogo, doc->layers.nogo.nogo);
  EXPECT_EQ(back->base.cells, doc->layers.grid.cells);
}

}  // namespace
}  // namespace mapstation::mapping
