// Configuration space, polygonization and the boustrophedon decomposition on hand-made maps.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <utility>
#include <vector>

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

// The sweep line's intervals as the plain definition gives them: every sample of every column of
// the rotated grid looked up, the gaps of rasterized edges (up to 6 samples) closed, intervals
// shorter than 2 samples dropped. sweepColumns samples only near the shape; it must agree.
std::vector<std::vector<std::pair<int, int>>> everySampleIntervals(const Mask& shape, const SweepColumns& sc) {
  double qmaxx = -1e300, qmaxy = -1e300;
  for (const auto& [cx, cy] : {std::pair<double, double>{0, 0}, {double(shape.width), 0}, {0, double(shape.height)},
                               {double(shape.width), double(shape.height)}}) {
    qmaxx = std::max(qmaxx, sc.ca * cx - sc.sa * cy);
    qmaxy = std::max(qmaxy, sc.sa * cx + sc.ca * cy);
  }
  const int cols = static_cast<int>(std::ceil(qmaxx - sc.qminx)) + 1;
  const int rows = static_cast<int>(std::ceil(qmaxy - sc.qminy)) + 1;
  const auto inside = [&](int i, int j) {
    const double qx = sc.qminx + i + 0.5, qy = sc.qminy + j + 0.5;
    return shape.on(static_cast<int>(std::floor(sc.ca * qx + sc.sa * qy)),
                    static_cast<int>(std::floor(-sc.sa * qx + sc.ca * qy)));
  };
  std::vector<std::vector<std::pair<int, int>>> out(cols);
  for (int i = 0; i < cols; ++i) {
    std::vector<std::pair<int, int>> runs;
    for (int j = 0; j < rows; ++j) {
      if (!inside(i, j)) continue;
      if (!runs.empty() && j - runs.back().second - 1 <= 6) runs.back().second = j;
      else runs.emplace_back(j, j);
    }
    for (const auto& r : runs)
      if (r.second - r.first + 1 >= 2) out[i].push_back(r);
  }
  return out;
}

TEST(Decomposition, SweepColumnsSampleOnlyNearTheShapeAndGiveEveryInterval) {
  // Scattered blobs and specks (single cells, lines, rectangles) in a large mostly empty grid,
  // some against each of the four borders (where columns enter and leave the grid, at the ends of
  // the sampled window), at axis-aligned, oblique and nearly axis-aligned angles; and a grid
  // inside from border to border. The samples skipped far from the shape change no interval.
  std::mt19937 rng(7);
  for (int trial = 0; trial < 7; ++trial) {
    Mask shape(180 + 37 * trial, 140 + 23 * trial);
    std::uniform_int_distribution<int> x(0, shape.width - 1), y(0, shape.height - 1), size(0, 30);
    const auto fill = [&shape](int x0, int y0, int w, int h) {
      for (int yy = std::max(0, y0); yy <= std::min(shape.height - 1, y0 + h); ++yy)
        for (int xx = std::max(0, x0); xx <= std::min(shape.width - 1, x0 + w); ++xx) shape.at(xx, yy) = 1;
    };
    if (trial == 6) {
      fill(0, 0, shape.width, shape.height);
    } else {
      for (int blob = 0; blob < 12; ++blob) {
        int x0 = x(rng), y0 = y(rng);
        const int w = size(rng) / (blob % 3 + 1), h = size(rng) / (blob % 2 + 1);
        if (blob == 0) x0 = 0;                           // against the left border
        if (blob == 1) y0 = 0;                           // the bottom
        if (blob == 2) x0 = shape.width - 1 - w / 2;     // the right
        if (blob == 3) y0 = shape.height - 1 - h / 2;    // the top
        fill(x0, y0, w, h);
      }
      fill(0, 0, 3, 0);  // a 4-cell strip along the bottom from the corner, and single corner cells
      shape.at(shape.width - 1, 0) = shape.at(0, shape.height - 1) = shape.at(shape.width - 1, shape.height - 1) = 1;
    }
    for (double deg : {0.0, 90.0, 0.3, 17.0, 45.0, 116.0, 139.0, 179.7}) {
      const SweepColumns sc = sweepColumns(shape, deg * M_PI / 180.0);
      const auto expected = everySampleIntervals(shape, sc);
      ASSERT_EQ(sc.intervals.size(), expected.size()) << "trial " << trial << " angle " << deg;
      for (std::size_t i = 0; i < expected.size(); ++i)
        ASSERT_EQ(sc.intervals[i], expected[i]) << "trial " << trial << " angle " << deg << " column " << i;
    }
  }
}

}  // namespace
}  // namespace mapstation::planning
