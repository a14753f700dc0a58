// "Fewer, longer lanes" (issue 21): a small obstacle no longer splits a cell, cells continue
// through critical points where their sweep continues, and a cell tries its own edge direction.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>

#include "mapstation/planning/boustrophedon_decomposition.hpp"
#include "mapstation/planning/configuration_space.hpp"
#include "mapstation/planning/coverage_planner.hpp"
#include "mapstation/planning/polygonization.hpp"
#include "planning_test_maps.hpp"

namespace mapstation::planning {
namespace {

using geometry::Occupancy;
using test::blankGrid;
using test::fillRect;

// A 4.5 m x 3.5 m room at 5 cm with a square obstacle of `side` cells in its middle.
geometry::OccupancyGrid roomWithObstacle(int side) {
  auto g = blankGrid(100, 80);
  fillRect(g, 5, 5, 95, 75, Occupancy::Free);
  const int x0 = 50 - side / 2, y0 = 40 - side / 2;
  fillRect(g, x0, y0, x0 + side, y0 + side, Occupancy::Occupied);
  return g;
}

// Every cell meets every grid column in at most one run of rows (lanes along y stay one run).
void expectMonotoneAlongColumns(const Decomposition& d, const Mask& region) {
  for (int x = 0; x < region.width; ++x) {
    std::map<int, int> runs;  // cell -> number of runs in this column
    int previous = -1;
    for (int y = 0; y < region.height; ++y) {
      const int l = d.label[static_cast<std::size_t>(y) * region.width + x];
      if (l >= 0 && l != previous) ++runs[l];
      previous = l;
    }
    for (const auto& [cell, n] : runs) EXPECT_EQ(n, 1) << "cell " << cell << " column " << x;
  }
}

TEST(LaneMerging, SmallObstacleNoLongerSplitsTheCell) {
  // A 10 cm post: its configuration-space hole (~0.6 m across, ~0.3 m²) is under 4 lane
  // spacings squared (1 m²), so the room stays one cell and the lanes bend around the post.
  const auto g = roomWithObstacle(2);
  const ConfigurationSpace cs = buildConfigurationSpace(g, {}, 0.25, std::nullopt);
  const Polygonization poly = polygonize(cs.reachable);
  ASSERT_EQ(poly.polygons.size(), 1u);
  ASSERT_EQ(poly.polygons[0].holes.size(), 1u);
  EXPECT_EQ(decompose(poly.simplified, cs.reachable, M_PI / 2, 0).cell_count, 4);  // the textbook split
  Mask shape = poly.simplified;
  const auto one_m2 = static_cast<std::size_t>(1.0 / (0.05 * 0.05));
  EXPECT_EQ(fillSmallHoles(shape, one_m2), 1u);
  const Decomposition d = decompose(shape, cs.reachable, M_PI / 2, 0);
  EXPECT_EQ(d.cell_count, 1);
  EXPECT_EQ(d.critical_points, 0);
  // The hole itself stays out of the cell: only reachable cells are labelled.
  for (std::size_t i = 0; i < d.label.size(); ++i) EXPECT_EQ(d.label[i] >= 0, cs.reachable.v[i] != 0);

  // The whole plan: one cell, covered, no collision; with the old rule (every obstacle splits)
  // the same room takes more cells.
  CoveragePlanOptions o;
  o.continue_cells = false;
  const CoveragePlan plan = planCoverage(g, {}, o);
  EXPECT_EQ(plan.decomposition.cell_count, 1);
  EXPECT_EQ(plan.small_obstacles_ignored, 1u);
  EXPECT_EQ(plan.collisions, 0u);
  EXPECT_GE(plan.covered_fraction, 0.99);
  o.small_obstacle_lane_areas = 0.0;
  o.min_cell_lane_areas = 0.0;
  const CoveragePlan split = planCoverage(g, {}, o);
  EXPECT_GT(split.decomposition.cell_count, 1);
  EXPECT_EQ(split.small_obstacles_ignored, 0u);
}

TEST(LaneMerging, LargeObstacleStillSplits) {
  // A 1 m pillar: its hole (~1.5 m across, > 2 m²) is an obstacle the sweep goes around.
  const auto g = roomWithObstacle(20);
  const ConfigurationSpace cs = buildConfigurationSpace(g, {}, 0.25, std::nullopt);
  const Polygonization poly = polygonize(cs.reachable);
  Mask shape = poly.simplified;
  EXPECT_EQ(fillSmallHoles(shape, static_cast<std::size_t>(1.0 / (0.05 * 0.05))), 0u);
  EXPECT_EQ(decompose(shape, cs.reachable, M_PI / 2, 0).cell_count, 4);
}

TEST(LaneMerging, CellsContinueThroughCriticalPoints) {
  // The textbook pillar: four cells (left, above, below, right). Continuing, the left cell runs on
  // into one side of the pillar and out on the right: two cells, both still monotone, one Reeb
  // edge pair between them.
  const auto g = roomWithObstacle(20);
  const ConfigurationSpace cs = buildConfigurationSpace(g, {}, 0.25, std::nullopt);
  const Polygonization poly = polygonize(cs.reachable);
  const Decomposition plain = decompose(poly.simplified, cs.reachable, M_PI / 2, 0, false);
  const Decomposition merged = decompose(poly.simplified, cs.reachable, M_PI / 2, 0, true);
  EXPECT_EQ(plain.cell_count, 4);
  EXPECT_EQ(merged.cell_count, 2);
  EXPECT_EQ(merged.critical_points, plain.critical_points);
  ASSERT_EQ(merged.reeb_edges.size(), 1u);
  EXPECT_EQ(merged.reeb_edges[0], std::make_pair(0, 1));
  expectMonotoneAlongColumns(plain, cs.reachable);
  expectMonotoneAlongColumns(merged, cs.reachable);
  std::size_t labelled = 0;
  for (int l : merged.label) labelled += l >= 0;
  EXPECT_EQ(labelled, cs.reachable_cells);

  // A comb: three bays open to one corridor. Without continuing the corridor and every bay are
  // cells; continuing, the corridor runs on into one of the bays.
  auto comb = blankGrid(160, 80);
  fillRect(comb, 5, 5, 155, 30, Occupancy::Free);  // the corridor along x
  for (int bay = 0; bay < 3; ++bay) fillRect(comb, 10 + 50 * bay, 30, 50 + 50 * bay, 75, Occupancy::Free);
  const ConfigurationSpace ccs = buildConfigurationSpace(comb, {}, 0.25, std::nullopt);
  const Polygonization cpoly = polygonize(ccs.reachable);
  // Lanes along x: the sweep line moves up through the corridor and meets the three bays.
  const Decomposition comb_plain = decompose(cpoly.simplified, ccs.reachable, 0.0, 0, false);
  const Decomposition comb_merged = decompose(cpoly.simplified, ccs.reachable, 0.0, 0, true);
  EXPECT_EQ(comb_plain.cell_count, 4);
  EXPECT_EQ(comb_merged.cell_count, 3);

  // The planner keeps whichever decomposition tours faster: never slower than the plain one.
  CoveragePlanOptions o;
  o.continue_cells = false;
  const CoveragePlan without = planCoverage(comb, {}, o);
  o.continue_cells = true;
  const CoveragePlan with = planCoverage(comb, {}, o);
  EXPECT_EQ(with.collisions, 0u);
  EXPECT_GE(with.covered_fraction, 0.99);
  EXPECT_LE(with.decomposition.cell_count, without.decomposition.cell_count);
}

TEST(LaneMerging, CellTriesItsOwnEdgeDirection) {
  // A large axis-aligned room and a long narrow wing at 30° off it: with only the map's two
  // strongest directions (0° and 90°), the wing is swept along its own 30° edges only when the
  // cells look at their own outlines.
  auto g = blankGrid(300, 200);
  fillRect(g, 10, 10, 150, 190, Occupancy::Free);
  const double c = std::cos(M_PI / 6), s = std::sin(M_PI / 6);
  for (int y = 0; y < g.height; ++y) {
    for (int x = 0; x < g.width; ++x) {
      const double px = x + 0.5 - 210.0, py = y + 0.5 - 100.0;
      const double u = c * px + s * py, v = -s * px + c * py;
      if (std::abs(u) < 85.0 && std::abs(v) < 14.0) g.at(x, y) = Occupancy::Free;
    }
  }
  CoveragePlanOptions o;
  o.max_directions = 2;
  o.cell_directions = false;
  const CoveragePlan global = planCoverage(g, {}, o);
  o.cell_directions = true;
  const CoveragePlan own = planCoverage(g, {}, o);
  const auto hasAngle = [](const CoveragePlan& p, double deg) {
    for (const PlanCell& cell : p.cell_sweeps) {
      double d = std::fmod(std::abs(cell.angle * 180.0 / M_PI - deg), 180.0);
      if (std::min(d, 180.0 - d) < 3.0) return true;
    }
    return false;
  };
  ASSERT_EQ(global.directions.size(), 2u);
  EXPECT_FALSE(hasAngle(global, 30.0));
  EXPECT_TRUE(hasAngle(own, 30.0));
  EXPECT_EQ(own.collisions, 0u);
  EXPECT_GE(own.covered_fraction, 0.99);
  EXPECT_LT(own.coverage_time_s, global.coverage_time_s);
}

}  // namespace
}  // namespace mapstation::planning
