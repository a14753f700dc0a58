// Plan staleness (#18): the plan step records the grid it planned on; an obstacle painted across
// the plan afterwards (saved, reopened) makes it stale and its collisions are counted again
// against the grid as it is now, instead of the "0 collisions" its report was written with.
#include "mapstation/session/plan_staleness.hpp"

#include <gtest/gtest.h>

#include "mapstation/io/grid_map_io.hpp"
#include "mapstation/mapping/grid_edits.hpp"
#include "mapstation/pipeline/pipeline.hpp"
#include "mapstation/pipeline/step_registry.hpp"
#include "mapstation/session/grid_commands.hpp"
#include "mapstation/session/session_document.hpp"
#include "mapstation/session/session_parts.hpp"
#include "test_data.hpp"

namespace mapstation::session {
namespace {

using geometry::Occupancy;

// A 5 x 4 m room (10 cm cells) with a wall of unknown around it, in a saved session.
std::filesystem::path roomSession(const std::string& name) {
  const auto dir = mapstation::test::freshTempDir(name);
  geometry::OccupancyGrid g(50, 40, 0.1, Occupancy::Unknown);
  g.origin_x = -1.0;
  g.origin_y = 2.0;
  for (int y = 2; y < 38; ++y)
    for (int x = 2; x < 48; ++x) g.at(x, y) = Occupancy::Free;
  io::writeGridMap(dir / "map.yaml", g);
  Session s;
  s.name = "room";
  s.grid_map = "map.yaml";
  saveSession(s, dir);
  return dir;
}

// Runs the real plan step on the session and saves.
void planAndSave(SessionDocument& doc) {
  auto step = pipeline::StepRegistry::standard().create("plan", {{"radius", 0.25}, {"seed", 1}});
  pipeline::Progress progress;
  pipeline::StepResult result = step->run(doc.session(), progress);
  ASSERT_TRUE(result.command);
  doc.stack().push(doc.session(), std::move(result.command));
  doc.save();
}

TEST(PlanStaleness, TheFingerprintSurvivesSaveAndReopenAndMovesWithEveryEdit) {
  const auto dir = roomSession("staleness_fingerprint");
  SessionDocument doc = SessionDocument::open(dir);
  const std::string before = gridFingerprint(*gridOf(doc.session()));
  EXPECT_EQ(before.rfind("fnv1a64:", 0), 0u) << before;
  EXPECT_EQ(before.size(), 8u + 16u);
  // Written and read back (PGM + YAML): the same grid, the same fingerprint.
  Session& s = doc.session();
  loadGrid(s);
  doc.stack().push(s, makeGridEditCommand(s, mapping::paintDisc(*s.grid_data, {1.0, 3.0}, 0.0, Occupancy::Occupied)));
  const std::string painted = gridFingerprint(*s.grid_data);
  EXPECT_NE(painted, before);
  doc.save();
  EXPECT_EQ(gridFingerprint(*gridOf(loadSession(dir))), painted);
  // A no-go cell is a change of the grid too; erasing it again gives the first fingerprint back
  // (an all-allowed mask is no mask).
  doc.stack().push(s, makeGridEditCommand(s, mapping::paintNoGoDisc(*s.grid_data, {2.0, 4.0}, 0.0, true)));
  const std::string nogo = gridFingerprint(*s.grid_data);
  EXPECT_NE(nogo, painted);
  doc.stack().push(s, makeGridEditCommand(s, mapping::paintNoGoDisc(*s.grid_data, {2.0, 4.0}, 0.0, false)));
  EXPECT_EQ(gridFingerprint(*s.grid_data), painted);
}

TEST(PlanStaleness, AnObstaclePaintedAcrossASavedPlanMakesItStaleWithItsCollisions) {
  const auto dir = roomSession("staleness_obstacle");
  {
    SessionDocument doc = SessionDocument::open(dir);
    planAndSave(doc);
    const PlanStaleness fresh = checkSessionPlan(doc.session());
    ASSERT_TRUE(fresh.error.empty()) << fresh.error;
    EXPECT_FALSE(fresh.stale);
    EXPECT_FALSE(fresh.made_from.empty());
    EXPECT_EQ(fresh.made_from, fresh.current);
    EXPECT_EQ(fresh.collisions, 0u);
    ASSERT_TRUE(fresh.reported_collisions);
    EXPECT_EQ(*fresh.reported_collisions, 0u);
    EXPECT_NE(fresh.summary().find("up to date"), std::string::npos) << fresh.summary();
  }
  // Reopened: still up to date (the fingerprint is in plan.json).
  SessionDocument doc = SessionDocument::open(dir);
  EXPECT_FALSE(checkSessionPlan(doc.session()).stale);
  // An obstacle painted across the plan's path (a 40 cm disc on a waypoint in the middle), saved.
  const auto plan = planOf(doc.session());
  const auto path = planPathFromCsv(plan->csv, dir / doc.session().plan);
  ASSERT_GE(path.size(), 4u);
  const Eigen::Vector2d middle = path[path.size() / 2];
  Session& s = doc.session();
  loadGrid(s);
  doc.stack().push(s, makeGridEditCommand(s, mapping::paintDisc(*s.grid_data, middle, 0.4, Occupancy::Occupied)));
  doc.save();
  SessionDocument reopened = SessionDocument::open(dir);
  const PlanStaleness stale = checkSessionPlan(reopened.session());
  ASSERT_TRUE(stale.error.empty()) << stale.error;
  EXPECT_TRUE(stale.stale);
  EXPECT_NE(stale.made_from, stale.current);
  EXPECT_GT(stale.collisions, 0u);
  EXPECT_EQ(*stale.reported_collisions, 0u);  // what the report was written with
  const std::string text = stale.summary();
  EXPECT_NE(text.find("stale"), std::string::npos) << text;
  EXPECT_NE(text.find(std::to_string(stale.collisions) + " collision"), std::string::npos) << text;
  EXPECT_NE(text.find("its report said 0"), std::string::npos) << text;
  // The obstacle erased again (not saved): the grid is the plan's again, no collision.
  SessionDocument back = SessionDocument::open(dir);
  Session& b = back.session();
  loadGrid(b);
  back.stack().push(b, makeGridEditCommand(b, mapping::paintDisc(*b.grid_data, middle, 0.4, Occupancy::Free)));
  EXPECT_EQ(checkSessionPlan(b).collisions, 0u);
}

TEST(PlanStaleness, APlanWithoutARecordedGridHasUnknownStalenessButItsCollisionsAreCounted) {
  geometry::OccupancyGrid g(30, 30, 0.1, Occupancy::Free);
  for (int y = 10; y < 20; ++y)
    for (int x = 10; x < 20; ++x) g.at(x, y) = Occupancy::Occupied;
  mapping::GridLayers layers;
  layers.grid = g;
  // Straight through the block, then a segment clear of it.
  const std::vector<Eigen::Vector2d> path{{0.5, 1.5}, {2.5, 1.5}, {2.5, 0.5}};
  const PlanStaleness r = checkPlanAgainstGrid(path, {{"collisions", 0}, {"options", {{"radius", 0.2}}}}, layers);
  ASSERT_TRUE(r.error.empty()) << r.error;
  EXPECT_TRUE(r.made_from.empty());
  EXPECT_FALSE(r.stale);
  EXPECT_GE(r.collisions, 1u);
  EXPECT_LT(r.collisions, path.size());  // the last segment is clear
  EXPECT_NE(r.summary().find("staleness unknown"), std::string::npos) << r.summary();
}

TEST(PlanStaleness, ABadPlanCsvIsAnErrorNamingTheFileAndLine) {
  try {
    planPathFromCsv("x,y,t\n1,2,0\n1,oops,1\n", "some/plan.csv");
    FAIL() << "parsed";
  } catch (const io::IoError& e) {
    EXPECT_NE(std::string(e.what()).find("some/plan.csv"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("line 3"), std::string::npos) << e.what();
  }
  Session s;
  s.folder = mapstation::test::freshTempDir("staleness_missing");
  s.grid_map = "none.yaml";
  s.plan = "none.csv";
  const PlanStaleness r = checkSessionPlan(s);
  EXPECT_TRUE(r.has_plan);
  EXPECT_FALSE(r.error.empty());
  EXPECT_NE(r.summary().find("none."), std::string::npos) << r.summary();
}

}  // namespace
}  // namespace mapstation::session
