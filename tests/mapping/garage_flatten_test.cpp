// Flatten on a short simulated garage drive (10 s, ground-truth poses) through the pipeline
// step, scored cell by cell against the world file.
#include <gtest/gtest.h>

#include "garage_truth.hpp"
#include "mapstation/io/grid_map_io.hpp"
#include "mapstation/mapping/grid_diff.hpp"
#include "mapstation/pipeline/step_registry.hpp"
#include "mapstation/session/session.hpp"
#include "test_data.hpp"

namespace ms = mapstation;

TEST(GarageFlatten, TenSecondDriveMatchesTheWorld) {
  const auto session_dir = ms::test::garageSessionWithTruePoses(10.0);
  const ms::session::Session s = ms::session::loadSession(session_dir);
  const auto out = ms::test::freshTempDir("garage_flatten_10s") / "garage.yaml";
  auto step = ms::pipeline::StepRegistry::standard().create("flatten", {{"output", out.string()}});
  ms::pipeline::Progress progress;
  const ms::pipeline::StepResult result = step->run(s, progress);
  ASSERT_TRUE(result.command);
  EXPECT_EQ(result.summary.figures["scans"], 100);
  EXPECT_EQ(result.summary.figures["deskewed_scans"], 99);  // all but the first

  // The grid is the command's (saving the session would write it to `out`).
  EXPECT_FALSE(std::filesystem::exists(out));
  ms::session::Session applied = s;
  result.command->apply(applied);
  const ms::geometry::OccupancyGrid grid = applied.grid_data->grid;
  const ms::test::GarageScore score = ms::test::scoreGarage(grid, ms::test::loadGarageWorld());
  std::cout << "[ garage 10 s ] " << score.text() << "\n";
  // A 10 s drive facing south-west from the middle sees about a sixth of the garage (measured
  // 169.9 m2 of 971 m2 truly free).
  EXPECT_GT(score.free_area, 0.15 * score.true_free_area);
  // Free cells that are truly blocked (pillars, cars, walls) are almost absent: the floor seen
  // under car bodies is in their shadow (measured 0.02 m2; 8.7 m2 without the ray test).
  EXPECT_LT(score.false_free, 0.001 * score.free_area);
  EXPECT_GT(score.occupied_correct, 3.0);
  EXPECT_LT(score.false_occupied, 0.03 * score.free_area);
}
