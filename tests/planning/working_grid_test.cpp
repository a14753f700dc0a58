// The working grid for fine maps (issue 21): the factor it picks, that its configuration space lies
// inside the map's, that a plan made on it never leaves the map's free space and covers the map,
// and that a map coarse enough is planned exactly as before.
#include <gtest/gtest.h>

#include <cmath>

#include "mapstation/planning/coverage_check.hpp"
#include "mapstation/planning/coverage_planner.hpp"
#include "mapstation/planning/working_grid.hpp"
#include "planning_test_maps.hpp"

namespace mapstation::planning {
namespace {

using test::fillRect;
using test::Occupancy;
using test::OccupancyGrid;

// A 0.02 m map of a 7 x 5 m hall: a wall with a door, pillars, a thin (one-cell) partition and a
// ragged obstacle, so walls of every thickness and odd offsets against the working cells occur.
OccupancyGrid fineHall() {
  const double res = 0.02;
  OccupancyGrid g(362, 262, res, Occupancy::Occupied);
  g.origin_x = -1.3, g.origin_y = 2.7;
  fillRect(g, 6, 6, 356, 256, Occupancy::Free);
  fillRect(g, 181, 6, 185, 120, Occupancy::Occupied);   // a wall with a 0.9 m door above it
  fillRect(g, 181, 165, 185, 256, Occupancy::Occupied);
  fillRect(g, 60, 60, 75, 75, Occupancy::Occupied);     // pillars, 0.3 m
  fillRect(g, 101, 171, 113, 190, Occupancy::Occupied);
  fillRect(g, 250, 40, 251, 150, Occupancy::Occupied);  // one-cell partition
  for (int i = 0; i < 40; ++i) fillRect(g, 280 + (i * 7) % 23, 190 + i, 284 + (i * 7) % 23, 191 + i, Occupancy::Occupied);
  fillRect(g, 300, 60, 330, 80, Occupancy::Unknown);    // unmapped patch
  return g;
}

TEST(WorkingGrid, FactorIsTheFinestMultipleAtLeastAnEighthOfTheRadius) {
  EXPECT_EQ(workingGridFactor(0.05, 0.25), 1);
  EXPECT_EQ(workingGridFactor(0.10, 0.25), 1);
  EXPECT_EQ(workingGridFactor(0.02, 0.25), 2);  // 0.04 m
  EXPECT_EQ(workingGridFactor(0.03, 0.25), 2);  // 0.06 m
  EXPECT_EQ(workingGridFactor(0.01, 0.25), 4);  // 0.04 m
  EXPECT_EQ(workingGridFactor(0.02, 0.5), 4);   // 0.08 m for a larger robot
}

TEST(WorkingGrid, ItsConfigurationSpaceLiesInsideTheMaps) {
  const OccupancyGrid map = fineHall();
  std::vector<std::uint8_t> nogo(map.cells.size(), 0);
  for (int y = 200; y < 240; ++y)
    for (int x = 20; x < 70; ++x) nogo[static_cast<std::size_t>(y) * map.width + x] = 1;
  const ConfigurationSpace fine = buildConfigurationSpace(map, nogo, 0.25, std::nullopt);
  for (int k : {2, 3, 4}) {
    const WorkingGrid wg = buildWorkingGrid(map, fine, 0.25, k);
    EXPECT_DOUBLE_EQ(wg.grid.resolution, 0.02 * k);
    EXPECT_DOUBLE_EQ(wg.grid.origin_x, map.origin_x);
    EXPECT_DOUBLE_EQ(wg.grid.origin_y, map.origin_y);
    const ConfigurationSpace coarse = buildConfigurationSpace(wg.grid, {}, 0.25, std::nullopt);
    std::size_t inside = 0;
    for (int cy = 0; cy < coarse.cspace.height; ++cy) {
      for (int cx = 0; cx < coarse.cspace.width; ++cx) {
        if (!coarse.cspace.on(cx, cy)) continue;
        for (int y = cy * k; y < (cy + 1) * k; ++y) {
          for (int x = cx * k; x < (cx + 1) * k; ++x) {
            ASSERT_TRUE(fine.cspace.on(x, y)) << "k " << k << ": working cell " << cx << "," << cy << " holds map cell "
                                              << x << "," << y << " outside the map's configuration space";
            ++inside;
          }
        }
      }
    }
    // Conservative, but not by much: most of the map's configuration space is kept.
    EXPECT_GT(static_cast<double>(inside), 0.85 * static_cast<double>(fine.cspace_cells)) << "k " << k;
    EXPECT_GT(wg.repaired_cells, 0u) << "k " << k;
  }
}

TEST(WorkingGrid, PlanOnAFineMapStaysInTheMapsFreeSpaceAndCoversIt) {
  const OccupancyGrid map = fineHall();
  CoveragePlanOptions options;
  options.tour_generations = 40;
  const CoveragePlan plan = planCoverage(map, {}, options);
  EXPECT_DOUBLE_EQ(plan.working_resolution, 0.04);
  EXPECT_EQ(plan.width, map.width);
  EXPECT_EQ(plan.height, map.height);
  EXPECT_DOUBLE_EQ(plan.resolution, map.resolution);
  ASSERT_EQ(plan.decomposition.label.size(), map.cells.size());
  ASSERT_GT(plan.path.size(), 10u);

  // Judged here on the map itself, independently of what the plan reports.
  const ConfigurationSpace fine = buildConfigurationSpace(map, {}, options.radius, std::nullopt);
  std::vector<Eigen::Vector2d> local;
  for (const auto& p : plan.path) local.emplace_back(p.x() - map.origin_x, p.y() - map.origin_y);
  const PathCheck check = checkPath(fine, local);
  EXPECT_EQ(check.collisions, 0u);
  // Stronger than the checker's one-cell tolerance: every sample half a map cell apart lies in a
  // map cell of the configuration space (clearance >= the radius).
  std::size_t outside = 0, samples = 0;
  for (std::size_t i = 1; i < local.size(); ++i) {
    const Eigen::Vector2d a = local[i - 1] / map.resolution, b = local[i] / map.resolution;
    const int n = std::max(1, static_cast<int>((b - a).norm() / 0.5));
    for (int s = 0; s <= n; ++s) {
      const Eigen::Vector2d q = a + (b - a) * (static_cast<double>(s) / n);
      ++samples;
      outside += !fine.cspace.on(static_cast<int>(std::floor(q.x())), static_cast<int>(std::floor(q.y())));
    }
  }
  EXPECT_EQ(outside, 0u) << "of " << samples << " samples";
  EXPECT_GE(check.covered_fraction, 0.99) << "DBG";
  // The plan reports the map's figures, not the working grid's.
  EXPECT_EQ(plan.collisions, 0u);
  EXPECT_NEAR(plan.covered_fraction, check.covered_fraction, 1e-12);
  EXPECT_NEAR(plan.reachable_area_m2, fine.reachable_cells * map.resolution * map.resolution, 1e-9);
  bool timed = false;
  for (const auto& [name, s] : plan.timings) timed |= name == "working grid";
  EXPECT_TRUE(timed);

  // Deterministic: the same plan again.
  const CoveragePlan again = planCoverage(map, {}, options);
  ASSERT_EQ(again.path.size(), plan.path.size());
  for (std::size_t i = 0; i < plan.path.size(); ++i) ASSERT_EQ(again.path[i], plan.path[i]);
}

// A fine map inside a wide unknown margin (most of the grid), the hall placed (dx, dy) map cells
// in: the plan lies in the map's free space, covers 99 % of it or more, and is reported in the
// whole map's cells. Returns the plan.
CoveragePlan planHallInUnknownMargin(int dx, int dy, double coverage_floor = CoveragePlanOptions{}.working_grid_coverage_floor) {
  const OccupancyGrid hall = fineHall();
  OccupancyGrid map(hall.width + 401, hall.height + 333, hall.resolution, Occupancy::Unknown);
  map.origin_x = 3.0, map.origin_y = -7.0, map.origin_yaw = 0.3;
  for (int y = 0; y < hall.height; ++y)
    for (int x = 0; x < hall.width; ++x) map.at(x + dx, y + dy) = hall.at(x, y);
  CoveragePlanOptions options;
  options.tour_generations = 40;
  options.working_grid_coverage_floor = coverage_floor;
  const CoveragePlan plan = planCoverage(map, {}, options);
  EXPECT_EQ(plan.width, map.width);
  EXPECT_EQ(plan.height, map.height);
  EXPECT_DOUBLE_EQ(plan.origin_x, map.origin_x);
  EXPECT_EQ(plan.decomposition.label.size(), map.cells.size());
  if (plan.decomposition.label.size() != map.cells.size()) return plan;
  EXPECT_EQ(plan.decomposition.label[0], -1);
  const ConfigurationSpace fine = buildConfigurationSpace(map, {}, options.radius, std::nullopt);
  const double c = std::cos(map.origin_yaw), s = std::sin(map.origin_yaw);
  std::vector<Eigen::Vector2d> local;
  for (const auto& p : plan.path) {
    const Eigen::Vector2d d = p - Eigen::Vector2d(map.origin_x, map.origin_y);
    local.emplace_back(c * d.x() + s * d.y(), -s * d.x() + c * d.y());
  }
  const PathCheck check = checkPath(fine, local);
  EXPECT_EQ(check.collisions, 0u);
  EXPECT_GE(check.covered_fraction, 0.99);
  EXPECT_NEAR(plan.covered_fraction, check.covered_fraction, 1e-9);
  EXPECT_NEAR(plan.reachable_area_m2, fine.reachable_cells * map.resolution * map.resolution, 1e-9);
  // Every labelled cell is a reachable one (labels landed where the cells are).
  std::size_t labelled_not_free = 0;
  for (std::size_t i = 0; i < map.cells.size(); ++i) {
    if (plan.decomposition.label[i] >= 0 && map.cells[i] != Occupancy::Free) ++labelled_not_free;
  }
  EXPECT_EQ(labelled_not_free, 0u);
  return plan;
}

TEST(WorkingGrid, AMapMostlyUnknownIsPlannedOnItsFreeBox) {
  // Placed an even number of map cells in, on the working cells: the working grid's plan.
  EXPECT_DOUBLE_EQ(planHallInUnknownMargin(210, 96).working_resolution, 0.04);
}

TEST(WorkingGrid, APlanUnderTheCoverageFloorIsMadeOnTheMap) {
  // The working grid's lanes may leave thin strips on the map (its coverage count is half a
  // working cell, the map's half a map cell): here it covers 99.2 % of the map. With the floor
  // above that, the map itself is planned, and covers 99 % and more.
  EXPECT_DOUBLE_EQ(planHallInUnknownMargin(211, 97, 0.995).working_resolution, 0.0);
}

TEST(WorkingGrid, ACoarseMapIsPlannedAsItIs) {
  OccupancyGrid map = test::blankGrid(140, 100, 0.05);
  fillRect(map, 4, 4, 136, 96, Occupancy::Free);
  fillRect(map, 60, 30, 70, 40, Occupancy::Occupied);
  CoveragePlanOptions options;
  options.tour_generations = 30;
  EXPECT_FALSE(planOnWorkingGrid(map, {}, options).has_value());
  const CoveragePlan with = planCoverage(map, {}, options);
  options.working_grid = false;
  const CoveragePlan without = planCoverage(map, {}, options);
  EXPECT_EQ(with.working_resolution, 0.0);
  ASSERT_EQ(with.path.size(), without.path.size());
  for (std::size_t i = 0; i < with.path.size(); ++i) ASSERT_EQ(with.path[i], without.path[i]);
  EXPECT_EQ(with.coverage_time_s, without.coverage_time_s);
}

TEST(WorkingGrid, CanBeTurnedOffAndKeepsTheMapsErrors) {
  const OccupancyGrid map = fineHall();
  CoveragePlanOptions options;
  options.tour_generations = 10;
  options.working_grid = false;
  EXPECT_FALSE(planOnWorkingGrid(map, {}, options).has_value());
  options.working_grid = true;
  // A start inside an obstacle is refused as on the map itself.
  options.start = Eigen::Vector2d(map.origin_x + 183 * 0.02, map.origin_y + 50 * 0.02);
  try {
    planCoverage(map, {}, options);
    FAIL() << "no error";
  } catch (const PlanningError& e) {
    EXPECT_NE(std::string(e.what()).find("inside an obstacle"), std::string::npos) << e.what();
  }
}

// The configuration space's distance transform and components run on the calling thread
// (grid_distance.cpp, no longer OpenCV's): the clearance is the exact centre-to-centre distance to
// the nearest non-free cell or the border, and the reachable part the largest 4-connected one.
TEST(WorkingGrid, ClearanceIsTheExactDistanceOnTheCallingThread) {
  OccupancyGrid g = test::blankGrid(37, 29, 0.05, Occupancy::Free);
  unsigned r = 12345;
  for (auto& c : g.cells) {
    r = r * 1103515245u + 12345u;
    if ((r >> 16) % 23 == 0) c = Occupancy::Occupied;
  }
  const ConfigurationSpace cs = buildConfigurationSpace(g, {}, 0.1, std::nullopt);
  for (int y = 0; y < g.height; ++y) {
    for (int x = 0; x < g.width; ++x) {
      long best = std::min(std::min(x + 1, g.width - x), std::min(y + 1, g.height - y));
      best *= best;
      for (int qy = 0; qy < g.height; ++qy)
        for (int qx = 0; qx < g.width; ++qx)
          if (g.at(qx, qy) != Occupancy::Free) best = std::min(best, static_cast<long>((qx - x) * (qx - x) + (qy - y) * (qy - y)));
      ASSERT_EQ(cs.clearance[static_cast<std::size_t>(y) * g.width + x], std::sqrt(static_cast<float>(best))) << x << "," << y;
    }
  }
  // Two rooms joined only diagonally are two components: the larger one is planned.
  OccupancyGrid two = test::blankGrid(60, 30, 0.05);
  fillRect(two, 2, 2, 22, 22, Occupancy::Free);
  fillRect(two, 22, 22, 58, 28, Occupancy::Free);
  const ConfigurationSpace cs2 = buildConfigurationSpace(two, {}, 0.05, std::nullopt);
  EXPECT_TRUE(cs2.reachable.on(10, 10));
  EXPECT_FALSE(cs2.reachable.on(40, 25));
  EXPECT_LT(cs2.reachable_cells, cs2.cspace_cells);
}

}  // namespace
}  // namespace mapstation::planning
