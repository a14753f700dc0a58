// Every edit operation on tiny grids, with its undo and redo through the session's grid edit
// Commands (one CommandStack, as in the GUI).
#include <gtest/gtest.h>

#include "mapstation/io/error.hpp"
#include "mapstation/mapping/grid_edits.hpp"
#include "grid_session.hpp"
#include "mapstation/session/session_parts.hpp"
#include "test_data.hpp"

namespace mm = mapstation::mapping;
using mapstation::geometry::Occupancy;
using mapstation::geometry::OccupancyGrid;

namespace {

// A w x h grid of 1 m cells from text rows, top row first: '#' occupied, '.' free, '?' unknown.
mm::GridLayers gridFrom(const std::vector<std::string>& rows) {
  mm::GridLayers layers;
  const int h = static_cast<int>(rows.size()), w = static_cast<int>(rows[0].size());
  layers.grid = OccupancyGrid(w, h, 1.0);
  for (int r = 0; r < h; ++r) {
    for (int x = 0; x < w; ++x) {
      const char c = rows[r][x];
      layers.grid.at(x, h - 1 - r) = c == '#' ? Occupancy::Occupied : c == '.' ? Occupancy::Free : Occupancy::Unknown;
    }
  }
  return layers;
}

std::vector<std::string> rowsOf(const OccupancyGrid& g) {
  std::vector<std::string> rows;
  for (int y = g.height - 1; y >= 0; --y) {
    std::string row;
    for (int x = 0; x < g.width; ++x) {
      const Occupancy v = g.at(x, y);
      row += v == Occupancy::Occupied ? '#' : v == Occupancy::Free ? '.' : '?';
    }
    rows.push_back(row);
  }
  return rows;
}

std::vector<std::string> maskRowsOf(const mm::GridLayers& l) {
  std::vector<std::string> rows;
  for (int y = l.grid.height - 1; y >= 0; --y) {
    std::string row;
    for (int x = 0; x < l.grid.width; ++x) row += l.nogo.isNoGo(x, y) ? 'X' : '-';
    rows.push_back(row);
  }
  return rows;
}

// Applies the diff as a session Command, checks the result, then undo restores and redo re-applies.
void expectEditAndUndo(const std::vector<std::string>& before, const mm::GridDiff& diff,
                       const std::vector<std::string>& after) {
  mapstation::test::GridSession editor(gridFrom(before));
  ASSERT_EQ(editor.apply(diff), !diff.empty());
  EXPECT_EQ(rowsOf(editor.layers().grid), after) << diff.label;
  if (diff.empty()) return;
  EXPECT_EQ(editor.undoLabel(), diff.label);
  editor.undo();
  EXPECT_EQ(rowsOf(editor.layers().grid), before) << "undo of " << diff.label;
  EXPECT_TRUE(editor.isClean());
  editor.redo();
  EXPECT_EQ(rowsOf(editor.layers().grid), after) << "redo of " << diff.label;
  EXPECT_FALSE(editor.isClean());
}

const std::vector<std::string> kEmpty5 = {".....", ".....", ".....", ".....", "....."};

}  // namespace

TEST(GridEdits, BrushDisc) {
  const auto layers = gridFrom(kEmpty5);
  // Centre of cell (2, 2) is (2.5, 2.5); radius 1 reaches the 4-neighbours' centres.
  expectEditAndUndo(kEmpty5, mm::paintDisc(layers, {2.5, 2.5}, 1.0, Occupancy::Occupied),
                    {".....", "..#..", ".###.", "..#..", "....."});
  // A zero radius paints the cell under the centre only.
  expectEditAndUndo(kEmpty5, mm::paintDisc(layers, {0.2, 4.9}, 0.0, Occupancy::Unknown),
                    {"?....", ".....", ".....", ".....", "....."});
  // Painting a value a cell already has changes nothing: no diff, no undo entry.
  EXPECT_TRUE(mm::paintDisc(layers, {2.5, 2.5}, 1.0, Occupancy::Free).empty());
}

TEST(GridEdits, BrushStrokeHasNoGaps) {
  const auto layers = gridFrom(kEmpty5);
  const auto diff = mm::paintStroke(layers, {{0.5, 0.5}, {4.5, 4.5}}, 0.0, Occupancy::Occupied);
  expectEditAndUndo(kEmpty5, diff, {"....#", "...#.", "..#..", ".#...", "#...."});
  EXPECT_EQ(diff.label, "paint obstacle");
}

TEST(GridEdits, RectangleAndPolygon) {
  const auto layers = gridFrom(kEmpty5);
  expectEditAndUndo(kEmpty5, mm::fillRectangle(layers, {3.9, 0.1}, {1.1, 2.9}, Occupancy::Occupied),
                    {".....", ".....", ".###.", ".###.", ".###."});
  // A triangle: centres (x+0.5, y+0.5) on or below the diagonal y = x (the border is inside).
  expectEditAndUndo(kEmpty5, mm::fillPolygon(layers, {{0, 0}, {5, 0}, {5, 5}}, Occupancy::Unknown),
                    {"....?", "...??", "..???", ".????", "?????"});
  // Fewer than 3 vertices: nothing.
  EXPECT_TRUE(mm::fillPolygon(layers, {{0, 0}, {5, 5}}, Occupancy::Occupied).empty());
  // Shapes reaching outside the grid are clipped.
  expectEditAndUndo(kEmpty5, mm::fillRectangle(layers, {-10, -10}, {1.0, 100}, Occupancy::Occupied),
                    {"#....", "#....", "#....", "#....", "#...."});
}

TEST(GridEdits, ShapesFollowOriginAndResolution) {
  mm::GridLayers layers = gridFrom(kEmpty5);
  layers.grid.resolution = 0.1;
  layers.grid.origin_x = -1.0;
  layers.grid.origin_y = 2.0;
  const auto diff = mm::paintDisc(layers, {-0.75, 2.15}, 0.0, Occupancy::Occupied);  // cell (2, 1)
  ASSERT_EQ(diff.cells.size(), 1u);
  EXPECT_EQ(diff.cells[0].index, 1u * 5 + 2);
  // A yawed map: the map frame is rotated 90 deg, so +x of the grid points along world +y.
  layers.grid.origin_x = layers.grid.origin_y = 0.0;
  layers.grid.origin_yaw = M_PI / 2;
  const auto yawed = mm::paintDisc(layers, {-0.15, 0.25}, 0.0, Occupancy::Occupied);  // grid (2, 1)
  ASSERT_EQ(yawed.cells.size(), 1u);
  EXPECT_EQ(yawed.cells[0].index, 1u * 5 + 2);
  const Eigen::Vector2d c = mm::cellCenter(layers.grid, 2, 1);
  EXPECT_NEAR(c.x(), -0.15, 1e-12);
  EXPECT_NEAR(c.y(), 0.25, 1e-12);
  EXPECT_EQ(mm::cellOf(layers.grid, c), Eigen::Vector2i(2, 1));
}

TEST(GridEdits, NoGoLayerPaintEraseAndUndo) {
  mapstation::test::GridSession editor(gridFrom(kEmpty5));
  EXPECT_TRUE(editor.layers().nogo.nogo.empty());
  ASSERT_TRUE(editor.apply(mm::fillNoGoPolygon(editor.layers(), {{1, 1}, {4, 1}, {4, 3}, {1, 3}}, true)));
  EXPECT_EQ(maskRowsOf(editor.layers()), (std::vector<std::string>{"-----", "-----", "-XXX-", "-XXX-", "-----"}));
  EXPECT_EQ(rowsOf(editor.layers().grid), kEmpty5);  // the grid itself is untouched
  ASSERT_TRUE(editor.apply(mm::paintNoGoDisc(editor.layers(), {2.5, 2.5}, 0.0, false)));
  EXPECT_EQ(editor.undoLabel(), "erase no-go");
  EXPECT_EQ(maskRowsOf(editor.layers()), (std::vector<std::string>{"-----", "-----", "-X-X-", "-XXX-", "-----"}));
  editor.undo();
  EXPECT_EQ(maskRowsOf(editor.layers()), (std::vector<std::string>{"-----", "-----", "-XXX-", "-XXX-", "-----"}));
  editor.undo();
  EXPECT_EQ(editor.layers().nogo.count(), 0u);
  EXPECT_FALSE(editor.canUndo());
  editor.redo();
  editor.redo();
  EXPECT_EQ(editor.layers().nogo.count(), 5u);
  EXPECT_FALSE(editor.canRedo());
  // Erasing where nothing is no-go changes nothing.
  EXPECT_TRUE(mm::paintNoGoDisc(editor.layers(), {0.5, 0.5}, 0.4, false).empty());
}

TEST(GridEdits, OpenRemovesThinObstaclesCloseFillsGaps) {
  const std::vector<std::string> before = {
      ".......", ".###...", ".###.#.", ".###...", ".......", "#.#.#..", "......."};
  const auto layers = gridFrom(before);
  expectEditAndUndo(before, mm::openObstacles(layers, 1),
                    {".......", ".###...", ".###...", ".###...", ".......", ".......", "......."});
  const std::vector<std::string> gaps = {"#.#", "#.#", "###"};
  expectEditAndUndo(gaps, mm::closeObstacles(gridFrom(gaps), 1), {"###", "###", "###"});
  EXPECT_THROW(mm::openObstacles(layers, 0), std::invalid_argument);
}

TEST(GridEdits, RemoveSpecksKeepsWalls) {
  const std::vector<std::string> before = {
      "#########", "#.......#", "#.#...?.#", "#.......#", "#.##....#", "#.......#", "#########"};
  const std::vector<std::string> clean = {
      "#########", "#.......#", "#.......#", "#.......#", "#.......#", "#.......#", "#########"};
  // The lone obstacle, the unknown cell and the 2-cell group are islands; the wall is not.
  expectEditAndUndo(before, mm::removeSpecks(gridFrom(before), 2), clean);
  // With max 1 the 2-cell group stays.
  expectEditAndUndo(before, mm::removeSpecks(gridFrom(before), 1),
                    {"#########", "#.......#", "#.......#", "#.......#", "#.##....#", "#.......#", "#########"});
  // A group touching the wall is part of it, not a speck.
  const std::vector<std::string> touching = {"#####", "#..##", "#...#", "#####"};
  EXPECT_TRUE(mm::removeSpecks(gridFrom(touching), 3).empty());
}

TEST(GridEdits, KeepLargestFreeRegion) {
  const std::vector<std::string> before = {"....#.", "....#.", "######", "..#...", "..#..."};
  const auto layers = gridFrom(before);
  // Regions: top-left 8, top-right 2, bottom-left 4, bottom-right 6 cells; 4-connectivity.
  expectEditAndUndo(before, mm::keepLargestFreeRegion(layers),
                    {"....#?", "....#?", "######", "??#???", "??#???"});
  expectEditAndUndo(before, mm::keepLargestFreeRegion(layers, Eigen::Vector2d(5.5, 0.5)),
                    {"????#?", "????#?", "######", "??#...", "??#..."});
  EXPECT_THROW(mm::keepLargestFreeRegion(layers, Eigen::Vector2d(3.5, 2.5)), std::invalid_argument);
  // Diagonal contact does not connect (a robot cannot pass a corner-to-corner gap).
  const std::vector<std::string> diagonal = {".#", "#."};
  const auto d = mm::keepLargestFreeRegion(gridFrom(diagonal));
  EXPECT_EQ(d.cells.size(), 1u);
}

TEST(GridEditCommands, HistoryUndoRedoAndCleanState) {
  mapstation::test::GridSession editor(gridFrom(kEmpty5));
  EXPECT_FALSE(editor.canUndo());
  editor.undo();  // harmless
  EXPECT_FALSE(editor.apply(mm::GridDiff{}));  // empty diffs are not history
  ASSERT_TRUE(editor.apply(mm::paintDisc(editor.layers(), {0.5, 0.5}, 0, Occupancy::Occupied)));
  editor.markClean();
  ASSERT_TRUE(editor.apply(mm::paintDisc(editor.layers(), {1.5, 0.5}, 0, Occupancy::Occupied)));
  ASSERT_TRUE(editor.apply(mm::paintDisc(editor.layers(), {2.5, 0.5}, 0, Occupancy::Occupied)));
  EXPECT_EQ(editor.historySize(), 3u);
  editor.undo();
  editor.undo();
  EXPECT_TRUE(editor.isClean());
  EXPECT_EQ(rowsOf(editor.layers().grid).back(), "#....");
  // A new edit drops the redo tail.
  ASSERT_TRUE(editor.apply(mm::paintDisc(editor.layers(), {4.5, 0.5}, 0, Occupancy::Occupied)));
  EXPECT_FALSE(editor.canRedo());
  EXPECT_EQ(editor.historySize(), 2u);
  EXPECT_EQ(rowsOf(editor.layers().grid).back(), "#...#");
  editor.undo();
  EXPECT_TRUE(editor.isClean());
}

TEST(GridEditCommands, StaleDiffIsRefusedWithoutChange) {
  mapstation::test::GridSession editor(gridFrom(kEmpty5));
  const auto diff = mm::paintDisc(editor.layers(), {0.5, 0.5}, 0, Occupancy::Occupied);
  ASSERT_TRUE(editor.apply(diff));
  EXPECT_THROW(editor.apply(diff), std::invalid_argument);  // made for the state before
  EXPECT_EQ(editor.historySize(), 1u);
  mm::GridDiff outside;
  outside.label = "bad";
  outside.cells.push_back({1000, Occupancy::Free, Occupancy::Occupied});
  EXPECT_THROW(editor.apply(outside), std::invalid_argument);
  EXPECT_EQ(rowsOf(editor.layers().grid).back(), "#....");
}

TEST(GridEditCommands, SaveAndLoadKeepGridAndMask) {
  const auto dir = mapstation::test::freshTempDir("grid_editor_save");
  mapstation::test::GridSession editor(gridFrom({"#..", ".?.", "..#"}));
  ASSERT_TRUE(editor.apply(mm::paintNoGoDisc(editor.layers(), {1.5, 2.5}, 0, true)));
  editor.save(dir / "m.yaml");
  EXPECT_TRUE(editor.isClean());
  auto loaded = mapstation::test::GridSession::load(dir / "m.yaml");
  EXPECT_EQ(rowsOf(loaded.layers().grid), (std::vector<std::string>{"#..", ".?.", "..#"}));
  EXPECT_EQ(maskRowsOf(loaded.layers()), (std::vector<std::string>{"-X-", "---", "---"}));
  // Erasing every zone and saving rewrites the mask, so the zone does not come back.
  ASSERT_TRUE(loaded.apply(mm::paintNoGoDisc(loaded.layers(), {1.5, 2.5}, 0, false)));
  loaded.save(dir / "m.yaml");
  EXPECT_EQ(mapstation::test::GridSession::load(dir / "m.yaml").layers().nogo.count(), 0u);
  // A map without mask loads with an empty mask layer.
  mapstation::test::GridSession plain(gridFrom({".."}));
  plain.save(dir / "plain.yaml");
  EXPECT_FALSE(std::filesystem::exists(dir / "plain.nogo.png"));
  EXPECT_TRUE(std::filesystem::exists(dir / "plain.pgm"));
  EXPECT_TRUE(mapstation::test::GridSession::load(dir / "plain.yaml").layers().nogo.nogo.empty());
}
