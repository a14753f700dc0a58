// Edits on the real maps of shared/data/gridmaps: clean-up operations and their undo restore the
// map bit for bit, the source's own no-go version becomes a mask layer that survives a save
// (edits as session Commands, saved by saveSession).
#include <gtest/gtest.h>

#include "mapstation/io/grid_map_io.hpp"
#include "mapstation/mapping/grid_edits.hpp"
#include "grid_session.hpp"
#include "mapstation/session/session_parts.hpp"
#include "test_data.hpp"

namespace mm = mapstation::mapping;
using mapstation::geometry::Occupancy;

TEST(GridEditsRealMaps, CleanUpAndUndoOnStrandsG4s) {
  MAPSTATION_SHARED_DATA_OR_SKIP(dir, "gridmaps/strands_g4s_y2");
  auto editor = mapstation::test::GridSession::load(dir / "g4s_y2.yaml");
  const auto original = editor.layers().grid.cells;
  const double free_before = editor.layers().grid.freeArea();
  // The README: 383.5 m2 free, the largest (8-connected) free region 382.4 m2.
  EXPECT_NEAR(free_before, 383.5, 0.5);
  ASSERT_TRUE(editor.apply(mm::removeSpecks(editor.layers(), 4)));
  const double after_specks = editor.layers().grid.freeArea();
  EXPECT_GT(after_specks, free_before);  // specks inside free space turned free
  EXPECT_LT(after_specks, free_before + 5.0);
  ASSERT_TRUE(editor.apply(mm::keepLargestFreeRegion(editor.layers())));
  const double largest = editor.layers().grid.freeArea();
  EXPECT_LT(largest, after_specks);
  EXPECT_GT(largest, 370.0);  // 4-connected after speck removal: close to the README's 382.4
  ASSERT_TRUE(editor.apply(mm::closeObstacles(editor.layers(), 1)));
  ASSERT_TRUE(editor.apply(mm::openObstacles(editor.layers(), 1)));
  // Opening with a 3 x 3 square also thins the map's 1-2 cell walls into free cells (why the GUI
  // shows the diff first); speck removal never does.
  EXPECT_GT(editor.layers().grid.freeArea(), largest);
  const auto edited = editor.layers().grid.cells;
  while (editor.canUndo()) editor.undo();
  EXPECT_EQ(editor.layers().grid.cells, original);
  while (editor.canRedo()) editor.redo();
  EXPECT_EQ(editor.layers().grid.cells, edited);
}

TEST(GridEditsRealMaps, SourceNoGoVersionBecomesAMaskLayer) {
  MAPSTATION_SHARED_DATA_OR_SKIP(dir, "gridmaps/strands_g4s_y2");
  auto editor = mapstation::test::GridSession::load(dir / "g4s_y2.yaml");
  const auto nogo_version = mapstation::io::readGridMap(dir / "g4s_y2_nogo.yaml");
  ASSERT_EQ(nogo_version.width, editor.layers().grid.width);
  ASSERT_EQ(nogo_version.height, editor.layers().grid.height);
  // The operators drew their zones as obstacles over free space: those cells are the zones.
  mm::GridDiff zones;
  zones.label = "import no-go zones";
  for (std::size_t i = 0; i < nogo_version.cells.size(); ++i) {
    if (editor.layers().grid.cells[i] == Occupancy::Free && nogo_version.cells[i] != Occupancy::Free) {
      zones.mask.push_back({static_cast<std::uint32_t>(i), 0, 1});
    }
  }
  ASSERT_GT(zones.mask.size(), 100u) << "the source's no-go version differs from the map";
  const std::size_t count = zones.mask.size();
  ASSERT_TRUE(editor.apply(std::move(zones)));
  const auto out = mapstation::test::freshTempDir("g4s_nogo") / "g4s.yaml";
  editor.save(out);
  const auto back = mapstation::test::GridSession::load(out);
  EXPECT_EQ(back.layers().nogo.count(), count);
  EXPECT_EQ(back.layers().nogo.nogo, editor.layers().nogo.nogo);
  EXPECT_EQ(back.layers().grid.cells, editor.layers().grid.cells);
}

TEST(GridEditsRealMaps, Gray205PitfallIsReportedOnUosRilo) {
  MAPSTATION_SHARED_DATA_OR_SKIP(dir, "gridmaps/uos_rilo");
  std::vector<std::string> warnings;
  mapstation::io::ReadReport report;
  const auto as_is = mapstation::io::readGridMap(dir / "rilo.yaml", &report);
  EXPECT_FALSE(report.warnings.empty());
  // The session reads gray 205 as unknown (what the planner plans on), with the reader's warnings.
  const auto fixed = mapstation::session::readGridFiles(dir / "rilo.yaml", &warnings);
  EXPECT_FALSE(warnings.empty());
  // The README: 3,639 m2 "free" as written. Once gray 205 is unknown only the 254 pixels stay
  // free: 463,437 of them = 1,158.6 m2 (the README's "about 859 m2" does not match the pixels).
  EXPECT_NEAR(as_is.freeArea(), 3638.8, 5.0);
  EXPECT_NEAR(fixed->grid.freeArea(), 463437 * 0.05 * 0.05, 0.01);
}
