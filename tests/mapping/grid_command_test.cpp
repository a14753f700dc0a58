// Grid edits as session Commands: one undo history with the rest of the session, exact revert,
// revisions bumped, refused on another map, a snapshot never sees a later edit; the grid written
// by saveSession with session.json; the restore eraser and the layer diff.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>

#include "mapstation/io/error.hpp"
#include "mapstation/io/grid_map_io.hpp"
#include "mapstation/mapping/grid_edits.hpp"
#include "mapstation/session/grid_commands.hpp"
#include "mapstation/session/session_parts.hpp"
#include "test_data.hpp"

namespace mapstation::mapping {
namespace {

using geometry::Occupancy;
using session::makeGridEditCommand;

GridLayers smallLayers() {
  GridLayers l;
  l.grid = geometry::OccupancyGrid(40, 30, 0.1, Occupancy::Free);
  for (int x = 0; x < 40; ++x) l.grid.at(x, 0) = Occupancy::Occupied;
  l.grid.at(5, 5) = Occupancy::Unknown;
  return l;
}

session::Session sessionWithGrid() {
  session::Session s;
  s.grid_map = "map/grid.yaml";
  s.grid_data = std::make_shared<GridLayers>(smallLayers());
  return s;
}

const GridLayers& layersOf(const session::Session& s) { return *s.grid_data; }

TEST(GridCommand, StrokeIsOneUndoThatRevertsEveryCellExactly) {
  session::Session s = sessionWithGrid();
  session::CommandStack stack;
  const auto before = layersOf(s).grid.cells;
  GridDiff diff = paintStroke(layersOf(s), {{0.5, 0.5}, {2.5, 1.5}}, 0.25, Occupancy::Occupied);
  const std::size_t changed = diff.cells.size();
  ASSERT_GT(changed, 10u);
  stack.push(s, makeGridEditCommand(s, std::move(diff)));
  EXPECT_EQ(stack.size(), 1u);
  EXPECT_EQ(s.revisions.grid, 1u);
  std::size_t differing = 0;
  for (std::size_t i = 0; i < before.size(); ++i) differing += before[i] != layersOf(s).grid.cells[i];
  EXPECT_EQ(differing, changed);
  EXPECT_EQ(stack.undoLabel(), "paint obstacle");

  stack.undo(s);
  EXPECT_EQ(layersOf(s).grid.cells, before);
  EXPECT_EQ(s.revisions.grid, 2u);
  stack.redo(s);
  differing = 0;
  for (std::size_t i = 0; i < before.size(); ++i) differing += before[i] != layersOf(s).grid.cells[i];
  EXPECT_EQ(differing, changed);
  EXPECT_EQ(s.revisions.grid, 3u);
}

TEST(GridCommand, NoGoPolygonSetsTheMaskAndUndoClearsIt) {
  session::Session s = sessionWithGrid();
  session::CommandStack stack;
  stack.push(s, makeGridEditCommand(s, fillNoGoPolygon(layersOf(s), {{1.0, 1.0}, {2.0, 1.0}, {2.0, 2.0}, {1.0, 2.0}}, true)));
  EXPECT_EQ(layersOf(s).nogo.count(), 100u);  // 10 x 10 cell centres inside the 1 m square
  EXPECT_TRUE(layersOf(s).nogo.isNoGo(15, 15));
  stack.undo(s);
  EXPECT_EQ(layersOf(s).nogo.count(), 0u);
}

TEST(GridCommand, RefusedWhenTheSessionNamesAnotherMapOrTheCellsMoved) {
  session::Session s = sessionWithGrid();
  session::CommandStack stack;
  auto command = makeGridEditCommand(s, paintDisc(layersOf(s), {1, 1}, 0.2, Occupancy::Occupied));
  s.grid_map = "other.yaml";
  EXPECT_THROW(stack.push(s, std::move(command)), std::invalid_argument);
  EXPECT_EQ(stack.size(), 0u);
  EXPECT_EQ(s.revisions.grid, 0u);

  s.grid_map = "map/grid.yaml";
  GridDiff diff = paintDisc(layersOf(s), {1, 1}, 0.2, Occupancy::Occupied);
  session::writableGrid(s)->grid.at(10, 10) = Occupancy::Unknown;  // not the state the diff was made for
  GridDiff stale = diff;
  stale.cells.push_back({static_cast<std::uint32_t>(10 * 40 + 10), Occupancy::Free, Occupancy::Occupied});
  const auto now = layersOf(s).grid.cells;
  EXPECT_THROW(stack.push(s, makeGridEditCommand(s, std::move(stale))), std::invalid_argument);
  EXPECT_EQ(layersOf(s).grid.cells, now);
}

TEST(GridCommand, ASnapshotKeepsTheGridItWasGiven) {
  session::Session s = sessionWithGrid();
  session::CommandStack stack;
  const session::Session snapshot = s;  // a running step's copy shares the grid
  stack.push(s, makeGridEditCommand(s, paintDisc(layersOf(s), {1, 1}, 0.3, Occupancy::Occupied)));
  EXPECT_NE(s.grid_data, snapshot.grid_data);  // copied before the change
  EXPECT_EQ(snapshot.grid_data->grid.cells, smallLayers().grid.cells);
  // Unshared now: the next edit changes the session's grid in place.
  const auto* before = s.grid_data.get();
  stack.push(s, makeGridEditCommand(s, paintDisc(layersOf(s), {2, 2}, 0.3, Occupancy::Occupied)));
  EXPECT_EQ(s.grid_data.get(), before);
}

TEST(GridCommand, UndoOfAStepPatchBringsBackTheEditedGrid) {
  session::Session s = sessionWithGrid();
  session::CommandStack stack;
  stack.push(s, makeGridEditCommand(s, paintDisc(layersOf(s), {1, 1}, 0.3, Occupancy::Occupied)));
  const auto edited = layersOf(s).grid.cells;
  session::SessionPatch patch;  // as the flatten step returns it
  patch.grid_map = "grid/map_2.yaml";
  auto fresh = std::make_shared<GridLayers>();
  fresh->grid = geometry::OccupancyGrid(4, 4, 0.5, Occupancy::Free);
  patch.grid_data = fresh;
  stack.push(s, session::makePatchCommand("flatten", std::move(patch)));
  EXPECT_EQ(layersOf(s).grid.width, 4);
  stack.undo(s);
  EXPECT_EQ(s.grid_map, "map/grid.yaml");
  EXPECT_EQ(layersOf(s).grid.cells, edited);
  stack.undo(s);
  EXPECT_EQ(layersOf(s).grid.cells, smallLayers().grid.cells);
  stack.redo(s);
  stack.redo(s);
  EXPECT_EQ(s.grid_map, "grid/map_2.yaml");
}

TEST(GridCommand, RestoreStrokeBringsBackTheOpenedValues) {
  session::Session s = sessionWithGrid();
  session::CommandStack stack;
  const geometry::OccupancyGrid base = layersOf(s).grid;
  stack.push(s, makeGridEditCommand(s, paintStroke(layersOf(s), {{0.2, 0.05}, {1.5, 0.05}}, 0.3, Occupancy::Unknown)));
  stack.push(s, makeGridEditCommand(s, restoreStroke(layersOf(s), base, {{0.2, 0.05}, {1.5, 0.05}}, 0.3)));
  EXPECT_EQ(layersOf(s).grid.cells, base.cells);
  EXPECT_TRUE(restoreStroke(layersOf(s), base, {{0.2, 0.05}}, 0.3).empty());
  stack.undo(s);
  EXPECT_NE(layersOf(s).grid.cells, base.cells);
}

TEST(GridCommand, DiffLayersTakesOneStateToTheOther) {
  GridLayers layers = smallLayers();
  GridLayers target = layers;
  target.grid.at(3, 3) = Occupancy::Occupied;
  target.ensureMask();
  target.nogo.nogo[7] = 1;
  const GridDiff diff = diffLayers(layers, target, "recover");
  EXPECT_EQ(diff.cells.size(), 1u);
  EXPECT_EQ(diff.mask.size(), 1u);
  applyDiff(layers, diff);
  EXPECT_EQ(layers.grid.cells, target.grid.cells);
  EXPECT_EQ(layers.nogo.nogo, target.nogo.nogo);
  GridLayers other;
  other.grid = geometry::OccupancyGrid(3, 3, 0.1);
  EXPECT_THROW(diffLayers(layers, other, "x"), std::invalid_argument);
}

TEST(GridCommand, SaveSessionWritesTheEditedGridWithTheMask) {
  const auto dir = test::freshTempDir("grid_command_roundtrip");
  session::Session s = sessionWithGrid();
  session::CommandStack stack;
  stack.push(s, makeGridEditCommand(s, paintDisc(layersOf(s), {2.0, 2.0}, 0.3, Occupancy::Occupied)));
  stack.push(s, makeGridEditCommand(s, paintNoGoDisc(layersOf(s), {3.0, 1.0}, 0.3, true)));
  session::saveSession(s, dir);
  const auto yaml = dir / "map" / "grid.yaml";
  EXPECT_TRUE(std::filesystem::exists(io::noGoMaskPathFor(yaml)));
  session::Session back = session::loadSession(dir);
  EXPECT_EQ(back.grid_map, "map/grid.yaml");
  ASSERT_NE(session::loadGrid(back), nullptr);
  EXPECT_EQ(back.grid_data->grid.cells, layersOf(s).grid.cells);
  EXPECT_EQ(back.grid_data->nogo.nogo, layersOf(s).nogo.nogo);

  // Unchanged since: the next save leaves the map's files alone.
  const auto written = std::filesystem::last_write_time(yaml);
  std::filesystem::last_write_time(yaml, written - std::chrono::hours(1));
  session::saveSession(s, dir);
  EXPECT_EQ(std::filesystem::last_write_time(yaml), written - std::chrono::hours(1));
  // Erasing every zone and saving rewrites the mask, so the zone does not come back.
  stack.push(s, makeGridEditCommand(s, paintNoGoDisc(layersOf(s), {3.0, 1.0}, 0.3, false)));
  session::saveSession(s, dir);
  session::Session again = session::loadSession(dir);
  EXPECT_EQ(session::loadGrid(again)->nogo.count(), 0u);
}

TEST(GridCommand, AFailedSaveLeavesEveryFileAsItWas) {
  const auto dir = test::freshTempDir("grid_command_failed_save");
  session::Session s = sessionWithGrid();
  session::CommandStack stack;
  session::saveSession(s, dir);
  const std::string json_before = io::readWholeFile(dir / "session.json");
  const std::string pgm_before = io::readWholeFile(dir / "map" / "grid.pgm");
  stack.push(s, makeGridEditCommand(s, paintDisc(layersOf(s), {2.0, 2.0}, 0.3, Occupancy::Occupied)));
  s.name = "renamed";
  // session.json's temporary cannot be created (a folder is in its way): the save fails after
  // the grid's files were staged, and none of them may have replaced the saved ones.
  std::filesystem::create_directories(dir / "session.json.tmp" / "blocker");
  EXPECT_THROW(session::saveSession(s, dir), io::IoError);
  EXPECT_EQ(io::readWholeFile(dir / "session.json"), json_before);
  EXPECT_EQ(io::readWholeFile(dir / "map" / "grid.pgm"), pgm_before);
  EXPECT_FALSE(std::filesystem::exists(dir / "map" / "grid.pgm.tmp"));
  std::filesystem::remove_all(dir / "session.json.tmp");
  session::saveSession(s, dir);
  EXPECT_NE(io::readWholeFile(dir / "map" / "grid.pgm"), pgm_before);
}

TEST(GridCommand, ATruncatedMaskIsAClearErrorNamingIt) {
  const auto dir = test::freshTempDir("grid_command_bad_mask");
  session::Session s = sessionWithGrid();
  session::CommandStack stack;
  stack.push(s, makeGridEditCommand(s, paintNoGoDisc(layersOf(s), {3.0, 1.0}, 0.3, true)));
  session::saveSession(s, dir);
  const auto mask = dir / "map" / "grid.nogo.png";
  const std::string bytes = io::readWholeFile(mask);
  {
    std::ofstream out(mask, std::ios::binary | std::ios::trunc);
    out << bytes.substr(0, bytes.size() / 3);
  }
  session::Session back = session::loadSession(dir);
  try {
    session::loadGrid(back);
    FAIL() << "a truncated mask loaded";
  } catch (const io::IoError& e) {
    EXPECT_NE(std::string(e.what()).find("grid.nogo.png"), std::string::npos) << e.what();
  }
  EXPECT_EQ(back.grid_data, nullptr);
}

}  // namespace
}  // namespace mapstation::mapping
