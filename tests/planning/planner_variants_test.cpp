// The full planner against its own baselines on small hand-made maps, all timed by the planner's
// time model (the checker's conventions): (a) one global direction with a greedy cell order and
// (b) the best direction per cell with an E-GTSP order. The margins asserted are well inside the
// measured ones (the measured ratio is in each test's comment), so they hold as a clear win, not noise.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "mapstation/planning/coverage_planner.hpp"
#include "planning_test_maps.hpp"

namespace mapstation::planning {
namespace {

using geometry::Occupancy;
using test::blankGrid;
using test::fillRect;

struct Times {
  double full = 0, one_direction = 0, global_greedy = 0;
};

Times planAll(const geometry::OccupancyGrid& g) {
  Times t;
  for (PlannerVariant v : {PlannerVariant::Full, PlannerVariant::OneDirection, PlannerVariant::GlobalGreedy}) {
    CoveragePlanOptions o;
    o.variant = v;
    const CoveragePlan plan = planCoverage(g, {}, o);
    EXPECT_EQ(plan.collisions, 0u) << plan.variant;
    EXPECT_GE(plan.covered_fraction, 0.99) << plan.variant;
    (v == PlannerVariant::Full ? t.full : v == PlannerVariant::OneDirection ? t.one_direction : t.global_greedy) =
        plan.coverage_time_s;
  }
  std::printf("full %.1f s, one-direction %.1f s, global-greedy %.1f s\n", t.full, t.one_direction, t.global_greedy);
  return t;
}

// An axis-aligned room joined by a doorway to a room turned by 30 degrees.
geometry::OccupancyGrid straightAndTurnedRoom() {
  auto g = test::rotatedRoom(3.0, 2.0, 30.0);
  const int n = g.width;
  geometry::OccupancyGrid out(n + 90, n, 0.05, Occupancy::Occupied);
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) out.at(x, y) = g.at(x, y);
  fillRect(out, n, n / 2 - 30, n + 85, n / 2 + 30, Occupancy::Free);
  fillRect(out, n / 2, n / 2 - 8, n + 5, n / 2 + 8, Occupancy::Free);  // the doorway corridor
  return out;
}

// A room with pillars in a row: many cells to order.
geometry::OccupancyGrid pillarHall() {
  auto g = blankGrid(200, 100);
  fillRect(g, 5, 5, 195, 95, Occupancy::Free);
  for (int k = 0; k < 4; ++k) fillRect(g, 30 + 40 * k, 35, 42 + 40 * k, 65, Occupancy::Occupied);
  return g;
}

// Rooms off a corridor (a comb).
geometry::OccupancyGrid comb() {
  auto g = blankGrid(200, 120);
  fillRect(g, 5, 5, 195, 30, Occupancy::Free);
  for (int k = 0; k < 4; ++k) fillRect(g, 10 + 48 * k, 30, 48 + 48 * k, 115, Occupancy::Free);
  return g;
}

// (b) sweeps each cell of the dominant decomposition in its best direction but cannot change the
// decomposition or mix directions; around the pillars the full planner's other decomposition and
// per-cell choices win. Measured: full 185.9 s, (b) 201.7 s (0.92), (a) 229.8 s (0.81).
TEST(PlannerVariants, FullBeatsBothBaselinesInAPillarHall) {
  const Times t = planAll(pillarHall());
  EXPECT_LT(t.full, 0.96 * t.one_direction);
  EXPECT_LT(t.full, 0.86 * t.global_greedy);
}

// Rooms off a corridor: the dominant direction runs the rooms' lanes across them. Measured: full
// 187.0 s, (b) and (a) 255.5 s (0.73).
TEST(PlannerVariants, FullBeatsBothBaselinesOnAComb) {
  const Times t = planAll(comb());
  EXPECT_LT(t.full, 0.8 * t.one_direction);
  EXPECT_LT(t.full, 0.8 * t.global_greedy);
}

// Two rooms of different orientation: one global direction sweeps the turned room at 30 degrees
// off its walls. Measured: full and (b) 111.9 s, (a) 126.2 s (0.89); (b) already finds the per-cell
// directions here, so the full planner only has to match it.
TEST(PlannerVariants, FullBeatsOneGlobalDirectionOnRoomsOfTwoOrientations) {
  const Times t = planAll(straightAndTurnedRoom());
  EXPECT_LT(t.full, 0.94 * t.global_greedy);
  EXPECT_LE(t.full, t.one_direction + 1e-9);
}

}  // namespace
}  // namespace mapstation::planning
