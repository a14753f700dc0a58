// Configuration space, polygonization and the boustrophedon decomposition on hand-made maps.
#include <gtest/gtest.h>

#include <cmath>

#include "mapstation/planning/boustrophedon_decomposition.hpp"
#include "mapstation/planning/configuration_space.hpp"
#include "mapstation/planning/polygonization.hpp"
#include "planning_test_maps.hpp"

namespace mapstation::planning {
namespace {

using test::blankGrid;
using test::fillRect;

TEST(ConfigurationSpace, ErodesByTheRadius) {
  // A 2 m x 1 m free room (40 x 20 cells) at 5 cm: radius 0.25 m = 5 cells (the checker's
  // convention, no margin).
  auto g = blankGrid(60, 40);
  fillRect(g, 10, 10, 50, 30, geometry::Occupancy::Free);
  const ConfigurationSpace cs = buildConfigurationSpace(g, {}, 0.25, std::nullopt);
  // The first free cell is 1 cell from the nearest obstacle centre; a cell qualifies at >= 5,
  // i.e. 5 cells in: columns 14..45 and rows 14..25 minus the corners' diagonal, ~32 x 12.
  EXPECT_FALSE(cs.cspace.on(13, 20));
  EXPECT_TRUE(cs.cspace.on(14, 20));
  EXPECT_TRUE(cs.cspace.on(45, 20));
  EXPECT_FALSE(cs.cspace.on(46, 20));
  EXPECT_EQ(cs.reachable_cells, cs.cspace_cells);
  EXPECT_NEAR(static_cast<double>(cs.cspace_cells), 32.0 * 12.0, 1.0);
}

TEST(ConfigurationSpace, UnknownAndNoGoAreObstacles) {
  auto g = blankGrid(60, 40);
  fillRect(g, 10, 10, 50, 30, geometry::Occupancy::Free);
  fillRect(g, 28, 10, 32, 30, geometry::Occupancy::Unknown);  // a band of unknown splits the room
  const ConfigurationSpace cs = buildConfigurationSpace(g, {}, 0.1, std::nullopt);
  EXPECT_FALSE(cs.cspace.on(30, 20));
  EXPECT_LT(cs.reachable_cells, cs.cspace_cells);  // only one side is reachable
  std::vector<std::uint8_t> nogo(g.cells.size(), 0);
  for (int y = 0; y < 40; ++y) nogo[y * 60 + 15] = 1;
  fillRect(g, 28, 10, 32, 30, geometry::Occupancy::Free);
  const ConfigurationSpace with_nogo = buildConfigurationSpace(g, nogo, 0.1, std::nullopt);
  EXPECT_FALSE(with_nogo.cspace.on(15, 20));
  EXPECT_FALSE(with_nogo.cspace.on(16, 20));  // 1 cell from the no-go column < 2 cells of radius
  EXPECT_TRUE(with_nogo.cspace.on(17, 20));   // exactly the radius away
}

TEST(ConfigurationSpace, BadInputsAreClearErrors) {
  auto g = blankGrid(40, 40);
  try {
    buildConfigurationSpace(g, {}, 0.25, std::nullopt);
    FAIL() << "no error for a map without free space";
  } catch (const PlanningError& e) {
    EXPECT_NE(std::string(e.what()).find("no free space"), std::string::npos) << e.what();
  }
  fillRect(g, 5, 5, 35, 35, geometry::Occupancy::Free);
  fillRect(g, 18, 18, 22, 22, geometry::Occupancy::Occupied);
  try {
    buildConfigurationSpace(g, {}, 0.25, Eigen::Vector2d(1.0, 1.0));  // cell (20, 20): occupied
    FAIL() << "no error for a start inside an obstacle";
  } catch (const PlanningError& e) {
    EXPECT_NE(std::string(e.what()).find("inside an obstacle"), std::string::npos) << e.what();
  }
  EXPECT_THROW(buildConfigurationSpace(g, {}, 0.25, Eigen::Vector2d(-5.0, 1.0)), PlanningError);
  try {
    buildConfigurationSpace(g, {}, 1.0, std::nullopt);  // a 2 m robot in a 1.5 m room
    FAIL() << "no error when the robot fits nowhere";
  } catch (const PlanningError& e) {
    EXPECT_NE(std::string(e.what()).find("fits nowhere"), std::string::npos) << e.what();
  }
}

TEST(Decomposition, EmptyRoomIsOneCell) {
  auto g = blankGrid(80, 60);
  fillRect(g, 5, 5, 75, 55, geometry::Occupancy::Free);
  const ConfigurationSpace cs = buildConfigurationSpace(g, {}, 0.25, std::nullopt);
  const Polygonization poly = polygonize(cs.reachable);
  ASSERT_EQ(poly.polygons.size(), 1u);
  EXPECT_TRUE(poly.polygons[0].holes.empty());
  EXPECT_EQ(poly.polygons[0].outer.size(), 4u);
  const auto dirs = dominantDirections(poly);
  ASSERT_GE(dirs.size(), 2u);
  EXPECT_NEAR(std::min(dirs[0], M_PI - dirs[0]) * std::abs(std::sin(dirs[0] * 2)), 0.0, 1e-9);  // 0° or 90°
  const Decomposition d = decompose(poly.simplified, cs.reachable, M_PI / 2, 0);
  EXPECT_EQ(d.cell_count, 1);
  EXPECT_TRUE(d.reeb_edges.empty());
}

TEST(Decomposition, PillarMakesFourCellsAndAReebCycle) {
  // The textbook case: a square obstacle in a room, sweep line moving along x: the cell left of
  // the pillar, the two beside it (above and below) and the cell right of it; the Reeb graph is
  // the cycle left-top-right-bottom.
  auto g = blankGrid(100, 80);
  fillRect(g, 5, 5, 95, 75, geometry::Occupancy::Free);
  fillRect(g, 40, 30, 60, 50, geometry::Occupancy::Occupied);
  const ConfigurationSpace cs = buildConfigurationSpace(g, {}, 0.25, std::nullopt);
  const Polygonization poly = polygonize(cs.reachable);
  ASSERT_EQ(poly.polygons.size(), 1u);
  EXPECT_EQ(poly.polygons[0].holes.size(), 1u);
  const Decomposition d = decompose(poly.simplified, cs.reachable, M_PI / 2, 0);  // lanes along y
  EXPECT_EQ(d.cell_count, 4);
  EXPECT_EQ(d.critical_points, 2);
  EXPECT_EQ(d.reeb_edges.size(), 4u);
  std::vector<int> degree(d.cell_count, 0);
  for (const auto& [a, b] : d.reeb_edges) ++degree[a], ++degree[b];
  for (int k : degree) EXPECT_EQ(k, 2);
  // Every reachable cell has a label, and the labels cover the cells of the region exactly.
  std::size_t labelled = 0;
  for (std::size_t i = 0; i < d.label.size(); ++i) {
    EXPECT_EQ(d.label[i] >= 0, cs.reachable.v[i] != 0);
    labelled += d.label[i] >= 0;
  }
  EXPECT_EQ(labelled, cs.reachable_cells);
}

TEST(Decomposition, StaircasesOfARotatedRoomAreNoCriticalPoints) {
  // A 6 m x 3 m room rotated by 30°: its walls are 1-cell staircases on the grid. Decomposed along
  // its own direction it stays one cell; the simplified polygon has the room's 4 corners (give or
  // take the rounding at the corners).
  const auto g = test::rotatedRoom(6.0, 3.0, 30.0);
  const ConfigurationSpace cs = buildConfigurationSpace(g, {}, 0.25, std::nullopt);
  const Polygonization poly = polygonize(cs.reachable, 1.5);
  ASSERT_EQ(poly.polygons.size(), 1u);
  EXPECT_LE(poly.polygons[0].outer.size(), 8u);
  const auto dirs = dominantDirections(poly);
  ASSERT_FALSE(dirs.empty());
  const double deg = dirs[0] * 180.0 / M_PI;
  EXPECT_TRUE(std::abs(deg - 30.0) < 2.0 || std::abs(deg - 120.0) < 2.0) << deg;
  for (double angle : {30.0 * M_PI / 180.0, 120.0 * M_PI / 180.0}) {
    const Decomposition d = decompose(poly.simplified, cs.reachable, angle, 0);
    EXPECT_EQ(d.cell_count, 1) << "angle " << angle * 180.0 / M_PI;
    EXPECT_EQ(d.critical_points, 0);
  }
}

TEST(Decomposition, SmallCellsMergeIntoANeighbour) {
  auto g = blankGrid(100, 80);
  fillRect(g, 5, 5, 95, 75, geometry::Occupancy::Free);
  fillRect(g, 40, 30, 60, 50, geometry::Occupancy::Occupied);
  const ConfigurationSpace cs = buildConfigurationSpace(g, {}, 0.25, std::nullopt);
  const Polygonization poly = polygonize(cs.reachable);
  const Decomposition all = decompose(poly.simplified, cs.reachable, M_PI / 2, 0);
  ASSERT_EQ(all.cell_count, 4);
  // Above the largest cell size, everything merges into one cell.
  const Decomposition merged = decompose(poly.simplified, cs.reachable, M_PI / 2, cs.reachable_cells + 1);
  EXPECT_EQ(merged.cell_count, 1);
  EXPECT_EQ(merged.merged_small_cells, 3);
}

}  // namespace
}  // namespace mapstation::planning
