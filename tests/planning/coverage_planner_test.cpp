// End-to-end coverage plans on tiny hand-made maps (known plans), the coverage and collision
// checks, determinism for a seed, bad inputs and the written outputs; one real map.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <sstream>

#include "mapstation/io/grid_map_io.hpp"
#include "mapstation/planning/cell_sweeps.hpp"
#include "mapstation/planning/coverage_check.hpp"
#include "mapstation/planning/coverage_planner.hpp"
#include "mapstation/planning/plan_output.hpp"
#include "planning_test_maps.hpp"
#include "test_data.hpp"

namespace mapstation::planning {
namespace {

using geometry::Occupancy;
using test::blankGrid;
using test::fillRect;

CoveragePlanOptions quick(PlannerVariant v = PlannerVariant::Full) {
  CoveragePlanOptions o;
  o.variant = v;
  o.tour_generations = 150;
  return o;
}

TEST(CoveragePlanner, NarrowCorridorIsOneStraightLane) {
  // A 4 m x 0.9 m corridor: the configuration space is narrower than one lane spacing, so the
  // optimal plan is one straight lane along it, driven rest to rest.
  auto g = blankGrid(100, 30);
  fillRect(g, 10, 6, 90, 24, Occupancy::Free);
  const CoveragePlan plan = planCoverage(g, {}, quick());
  EXPECT_EQ(plan.decomposition.cell_count, 1);
  EXPECT_EQ(plan.turns, 0);
  EXPECT_EQ(plan.fill_in_runs, 0);
  EXPECT_EQ(plan.collisions, 0u);
  EXPECT_GE(plan.covered_fraction, 0.999);
  ASSERT_GE(plan.path.size(), 2u);
  const Eigen::Vector2d d = plan.path.back() - plan.path.front();
  EXPECT_NEAR(std::abs(d.y()), 0.0, 1e-6);  // along x
  EXPECT_NEAR(plan.length_m, std::abs(d.x()), 1e-9);
  // The lane spans the configuration space: the 80 free cells minus 4 cells on either side (the
  // 5th cell from the wall has its centre 5 cells = the radius from the wall cell's centre).
  EXPECT_NEAR(plan.length_m, (80 - 8) * 0.05, 0.01);
  EXPECT_NEAR(plan.coverage_time_s, restToRestTime(plan.length_m, {}), 1e-9);
  // The shared vocabulary: what stopped the search, generations given vs run, the phases.
  const mapstation::common::RunSummary run = plan.run();
  EXPECT_TRUE(run.usable()) << run.brief();
  EXPECT_EQ(run.termination, plan.termination);
  EXPECT_EQ(run.iterations_given, quick().tour_generations);
  EXPECT_EQ(run.iterations_used, plan.tour.generations);
  EXPECT_LE(run.iterations_used, run.iterations_given);
  EXPECT_EQ(run.seconds, plan.runtime_s);
  EXPECT_EQ(run.phases, plan.timings);
  EXPECT_EQ(CoveragePlan{}.run().status, mapstation::common::RunStatus::NotRun);
}

// The rectangle's textbook plan: stop-turn-go lane changes (rounded turns and corners off).
CoveragePlanOptions squareTurns() {
  CoveragePlanOptions o = quick();
  o.rounded_turns = false;
  return o;
}

TEST(CoveragePlanner, RectangleIsSweptAlongItsLongSide) {
  // 6 m x 2 m room: lanes along the 6 m side need 2-3 lanes; along the 2 m side about 10.
  auto g = blankGrid(140, 60);
  fillRect(g, 10, 10, 130, 50, Occupancy::Free);
  const CoveragePlan plan = planCoverage(g, {}, squareTurns());
  ASSERT_EQ(plan.cell_sweeps.size(), 1u);
  EXPECT_NEAR(std::sin(plan.cell_sweeps[0].angle), 0.0, 1e-9);  // along x
  EXPECT_EQ(plan.collisions, 0u);
  EXPECT_GE(plan.covered_fraction, 0.995);
  // Known plan: the configuration space is 112 x 32 cells (4 cells off each wall: the checker's
  // convention, a centre at least the radius from every non-free cell centre), its cell centres
  // span 5.55 m x 1.55 m; 3 gaps, so 4 lanes of 5.5884 m (to the cells' outer edges less a tenth
  // of a cell of slack on each end) 0.3517 m apart, joined by 3 links; all rest to rest, 6 stops.
  const double lane = 6.2942 - 0.7058, link = (2.0275 - 0.9725) / 3.0;
  const double expected = 4 * restToRestTime(lane, {}) + 3 * restToRestTime(link, {});
  EXPECT_NEAR(plan.coverage_time_s, expected, 0.1);
  EXPECT_EQ(plan.turns, 6);
}

// The same rectangle with the full planner's defaults: the lanes 0.35 m apart leave no room for
// the U-turn's half circle, and two corners rounded into small arcs (corner_rounding.hpp) drive
// slower than the stops and the short link between them, so the planner keeps the square turns:
// rounding never makes a plan slower. In a hall with pillars the lanes' detours around them and
// the transfers become curves: fewer stops and less time than stop-turn-go, the same coverage
// and no collision, timed by the same model.
TEST(CoveragePlanner, CornersAreRoundedOnlyWhereThatIsFaster) {
  auto g = blankGrid(140, 60);
  fillRect(g, 10, 10, 130, 50, Occupancy::Free);
  const CoveragePlan square = planCoverage(g, {}, squareTurns());
  const CoveragePlan plan = planCoverage(g, {}, quick());
  EXPECT_LE(plan.coverage_time_s, square.coverage_time_s + 1e-9);

  auto hall = blankGrid(200, 140);
  fillRect(hall, 5, 5, 195, 135, Occupancy::Free);
  for (int k = 0; k < 5; ++k) fillRect(hall, 30 + 30 * k, 60 + 6 * k, 36 + 30 * k, 66 + 6 * k, Occupancy::Occupied);
  const CoveragePlan hall_square = planCoverage(hall, {}, squareTurns());
  const CoveragePlan hall_round = planCoverage(hall, {}, quick());
  EXPECT_EQ(hall_round.collisions, 0u);
  EXPECT_GE(hall_round.covered_fraction, 0.995);
  EXPECT_LT(hall_round.turns, hall_square.turns);
  EXPECT_LT(hall_round.coverage_time_s, hall_square.coverage_time_s);
  std::printf("pillar hall: square turns %.1f s (%d stops), rounded %.1f s (%d stops)\n", hall_square.coverage_time_s,
              hall_square.turns, hall_round.coverage_time_s, hall_round.turns);
  std::vector<Eigen::Vector2d> local = hall_round.path;  // origin 0, yaw 0: map frame = local frame
  EXPECT_NEAR(timePath(local, {}).total_time, hall_round.coverage_time_s, 1e-9);
}

TEST(CoveragePlanner, PillarRoomFullCoverageNoCollision) {
  auto g = blankGrid(100, 80);
  fillRect(g, 5, 5, 95, 75, Occupancy::Free);
  fillRect(g, 40, 30, 60, 50, Occupancy::Occupied);
  for (PlannerVariant v : {PlannerVariant::Full, PlannerVariant::OneDirection, PlannerVariant::GlobalGreedy,
                           PlannerVariant::NaiveLanes}) {
    const CoveragePlan plan = planCoverage(g, {}, quick(v));
    EXPECT_EQ(plan.collisions, 0u) << plan.variant;
    EXPECT_GE(plan.covered_fraction, 0.995) << plan.variant;
    EXPECT_GT(plan.coverage_time_s, 0.0);
    ASSERT_EQ(plan.t.size(), plan.path.size());
    for (std::size_t i = 1; i < plan.t.size(); ++i) EXPECT_GE(plan.t[i], plan.t[i - 1]);
    // The independent check agrees: nothing of the path gets within the radius of an obstacle.
    EXPECT_GE(plan.min_clearance_m, 0.25) << plan.variant;
  }
}

// A vertex on a cell corner next to an obstacle: unrounded it lies (by floor) in a cell the disc
// fits in, but the written path is rounded to 0.1 mm and the checker floors the rounded value into
// the neighbour, 3 cells (0.15 m) from the obstacle. The check counts both cells, the repair moves
// the vertex inside its own cell, and the rounded vertex then stays there.
TEST(CoveragePlanner, VertexOnACellCornerNextToAnObstacle) {
  auto g = blankGrid(30, 30, 0.05, Occupancy::Free);
  g.at(15, 15) = Occupancy::Occupied;
  const ConfigurationSpace cs = buildConfigurationSpace(g, {}, 0.25, std::nullopt);
  // Cell 11 of row 15 is 4 cells from the obstacle (the checker's limit: radius less one cell),
  // cell 12 is 3: the corner x = 12, y = 15 between them, a hair on the good side.
  const double res = 0.05;
  const Eigen::Vector2d corner(12.0 * res - 1e-12, 15.0 * res + 1e-12);
  ASSERT_EQ(cs.cellOf(corner), Eigen::Vector2i(11, 15));
  // Rounded to 0.1 mm it lies on the grid line: which cell the checker floors it into is up to the
  // last bit of the map origin's arithmetic (on uos_rilo it was the bad one).
  ASSERT_NEAR(std::round(corner.x() * 1e4) / 1e4 / res, 12.0, 1e-9);
  std::vector<Eigen::Vector2d> path{{5.5 * res, 15.5 * res}, corner};
  EXPECT_EQ(checkPath(cs, path).collisions, 1u);
  EXPECT_EQ(moveOffCellBoundaries(path, cs), 1u);
  EXPECT_EQ(path[0], Eigen::Vector2d(5.5 * res, 15.5 * res));  // a centre stays
  EXPECT_LE((path[1] - corner).norm(), 0.05 * res);
  EXPECT_EQ(checkPath(cs, path).collisions, 0u);
  const double rx = std::round(path[1].x() * 1e4) / 1e4, ry = std::round(path[1].y() * 1e4) / 1e4;
  EXPECT_EQ(static_cast<int>(std::floor(rx / res)), 11);
  EXPECT_EQ(static_cast<int>(std::floor(ry / res)), 15);
}

// The start room A (40 x 40 cells), a separate room B (20 x 20) behind a wall, and a one-cell slot
// (15 cells) out of A's top wall; radius 0.25 m = 5 cells, cover reach 5.5 cells. Counted by hand:
// A's configuration space is 32 x 32 cells; its four corner cells are 4 + 4 cells off it (5.66 > 5.5),
// as are B's four; the slot's first cell is 5 cells from A's configuration space, the other 14 more
// than 5.5; B's 400 cells less its corners are within reach of B's configuration space.
geometry::OccupancyGrid roomsWithSlot() {
  auto g = blankGrid(90, 70);
  fillRect(g, 5, 5, 45, 45, Occupancy::Free);   // A
  fillRect(g, 60, 5, 80, 25, Occupancy::Free);  // B
  fillRect(g, 25, 45, 26, 60, Occupancy::Free); // the slot
  return g;
}

TEST(UncoveredArea, CategoriesOfANothingCoveredMapCountedByHand) {
  const auto g = roomsWithSlot();
  const ConfigurationSpace cs = buildConfigurationSpace(g, {}, 0.25, Eigen::Vector2d(1.25, 1.25));
  ASSERT_EQ(cs.reachable_cells, 32u * 32u);
  const UncoveredArea u = classifyUncovered(cs, Mask(g.width, g.height), 0.25);
  const double cell = 0.05 * 0.05;
  EXPECT_NEAR(u.missed_reachable_m2, 1024 * cell, 1e-9);
  EXPECT_NEAR(u.missed_within_reach_m2, (1600 - 1024 - 4 + 1) * cell, 1e-9);
  EXPECT_NEAR(u.disconnected_m2, 396 * cell, 1e-9);
  EXPECT_NEAR(u.too_narrow_m2, (4 + 4 + 14) * cell, 1e-9);
  EXPECT_NEAR(u.total_m2(), (1600 + 400 + 15) * cell, 1e-9);  // a partition of the free area
}

// Every way of telling the classes apart (per cell, stamped around the boundaries, by distance
// transforms) gives the same areas to the last bit, on the hand-counted rooms (nothing covered)
// and on a real map with a third of its free cells covered in stripes.
TEST(UncoveredArea, EveryMethodGivesTheSameClasses) {
  const auto expectSame = [](const ConfigurationSpace& cs, const Mask& covered, const char* what) {
    const UncoveredArea a = classifyUncovered(cs, covered, 0.25, UncoveredMethod::PerCellDisc);
    for (const UncoveredMethod m : {UncoveredMethod::Auto, UncoveredMethod::StampedDisc, UncoveredMethod::DistanceTransforms}) {
      const UncoveredArea b = classifyUncovered(cs, covered, 0.25, m);
      EXPECT_EQ(a.missed_reachable_m2, b.missed_reachable_m2) << what << " method " << static_cast<int>(m);
      EXPECT_EQ(a.missed_within_reach_m2, b.missed_within_reach_m2) << what << " method " << static_cast<int>(m);
      EXPECT_EQ(a.disconnected_m2, b.disconnected_m2) << what << " method " << static_cast<int>(m);
      EXPECT_EQ(a.too_narrow_m2, b.too_narrow_m2) << what << " method " << static_cast<int>(m);
    }
    EXPECT_GT(a.missed_within_reach_m2, 0.0) << what;
    EXPECT_GT(a.disconnected_m2 + a.too_narrow_m2, 0.0) << what;
  };
  const auto g = roomsWithSlot();
  const ConfigurationSpace rooms = buildConfigurationSpace(g, {}, 0.25, Eigen::Vector2d(1.25, 1.25));
  expectSame(rooms, Mask(g.width, g.height), "rooms");
  MAPSTATION_SHARED_DATA_OR_SKIP(yaml, "gridmaps/giraff_sarmis2/Sarmis2_map_adj.yaml");
  const geometry::OccupancyGrid map = io::readGridMap(yaml);
  const ConfigurationSpace cs = buildConfigurationSpace(map, {}, 0.25, std::nullopt);
  Mask covered(map.width, map.height);
  for (int y = 0; y < map.height; ++y)
    for (int x = 0; x < map.width; ++x) covered.at(x, y) = (x / 7) % 3 == 0 && cs.free.on(x, y);
  expectSame(cs, covered, "giraff_sarmis2");
}

TEST(UncoveredArea, PlanReportsWhatItLeftAndWhy) {
  const auto g = roomsWithSlot();
  CoveragePlanOptions o = quick();
  o.start = Eigen::Vector2d(1.25, 1.25);
  o.coverage_target = 1.0;
  const CoveragePlan plan = planCoverage(g, {}, o);
  const double cell = 0.05 * 0.05;
  EXPECT_EQ(plan.collisions, 0u);
  EXPECT_DOUBLE_EQ(plan.covered_fraction, 1.0);
  EXPECT_NEAR(plan.uncovered.missed_reachable_m2, 0.0, 1e-9);
  // Nothing the path does reaches these: fixed by the map.
  EXPECT_NEAR(plan.uncovered.disconnected_m2, 396 * cell, 1e-9);
  EXPECT_NEAR(plan.uncovered.too_narrow_m2, 22 * cell, 1e-9);
  // Along A's walls: free cells the disc cannot stand on, at most the strip's 573 cells.
  EXPECT_GE(plan.uncovered.missed_within_reach_m2, 0.0);
  EXPECT_LE(plan.uncovered.missed_within_reach_m2, 573 * cell + 1e-9);
  const nlohmann::json j = planReport(plan, o);
  const auto& u = j["uncovered_m2"];
  EXPECT_NEAR(u["total"].get<double>(), u["missed_reachable"].get<double>() + u["missed_within_reach"].get<double>() +
                                            u["not_connected"].get<double>() + u["too_narrow"].get<double>(), 1e-9);
  EXPECT_NEAR(u["not_connected"].get<double>(), 396 * cell, 1e-9);
  EXPECT_NE(plan.uncoveredSummary().find("not connected to the start"), std::string::npos);
}

TEST(CoveragePlanner, CheckerCatchesACollisionAndMissingCoverage) {
  auto g = blankGrid(100, 80);
  fillRect(g, 5, 5, 95, 75, Occupancy::Free);
  fillRect(g, 40, 30, 60, 50, Occupancy::Occupied);
  const ConfigurationSpace cs = buildConfigurationSpace(g, {}, 0.25, std::nullopt);
  // Straight through the pillar.
  const PathCheck through = checkPath(cs, {{1.0, 2.0}, {4.0, 2.0}});
  EXPECT_EQ(through.collisions, 1u);
  // One short segment covers a little.
  const PathCheck little = checkPath(cs, {{1.0, 1.0}, {1.5, 1.0}});
  EXPECT_EQ(little.collisions, 0u);
  EXPECT_GT(little.covered_fraction, 0.0);
  EXPECT_LT(little.covered_fraction, 0.2);
  // The swept disc of a 1 m segment with radius 0.25 m counted as the checker does (radius plus
  // half a cell around the cells the path passes): 1 m x 0.55 m + a 0.275 m disc = 0.788 m².
  SweptDisc disc(100, 80, 0.05, 0.25);
  Mask all(100, 80, 1);
  const std::size_t n = disc.addSegment({1.0, 1.0}, {2.0, 1.0}, all);
  EXPECT_NEAR(n * 0.0025, 1.0 * 0.55 + M_PI * 0.275 * 0.275, 0.03);
}

TEST(CoveragePlanner, StartIsHonouredAndNoGoAvoided) {
  auto g = blankGrid(120, 60);
  fillRect(g, 5, 5, 115, 55, Occupancy::Free);
  std::vector<std::uint8_t> nogo(g.cells.size(), 0);
  for (int y = 0; y < 60; ++y)
    for (int x = 70; x < 80; ++x) nogo[y * 120 + x] = 1;  // a no-go band cuts the room in two
  CoveragePlanOptions o = quick();
  o.start = Eigen::Vector2d(1.0, 1.0);
  const CoveragePlan plan = planCoverage(g, nogo, o);
  ASSERT_FALSE(plan.path.empty());
  EXPECT_NEAR((plan.path.front() - *o.start).norm(), 0.0, 1e-9);
  EXPECT_EQ(plan.collisions, 0u);
  // The band's first cell centre is at 3.525 m; the checker's convention keeps a path point at
  // least the radius less one cell (its tolerance) from it, and so does the planner.
  for (const auto& p : plan.path) EXPECT_LT(p.x(), 70 * 0.05 + 0.025 - 0.25 + 0.05) << "entered the no-go band";
  // Only the start's side (x < 3.5 m) is reachable.
  EXPECT_LT(plan.reachable_area_m2, plan.cspace_area_m2 - 1.0);
}

TEST(CoveragePlanner, ANoGoMaskOfTheWrongSizeIsAnErrorNamingBothSizes) {
  // A map mostly unknown (planned on its free box) and a fine one (on a working grid): the mask is
  // checked before either front end reads it, too short or too long.
  auto coarse = blankGrid(400, 300, 0.05, Occupancy::Unknown);
  fillRect(coarse, 100, 100, 160, 140, Occupancy::Free);
  auto fine = blankGrid(200, 150, 0.02, Occupancy::Unknown);
  fillRect(fine, 20, 20, 180, 130, Occupancy::Free);
  for (const auto* g : {&coarse, &fine}) {
    for (const std::size_t n : {g->cells.size() - 1, g->cells.size() + 7, std::size_t{4}}) {
      const std::vector<std::uint8_t> nogo(n, 0);
      try {
        planCoverage(*g, nogo, quick());
        ADD_FAILURE() << "a mask of " << n << " cells for " << g->cells.size() << " was taken";
      } catch (const PlanningError& e) {
        EXPECT_NE(std::string(e.what()).find("the no-go mask is " + std::to_string(n) + " cells, the map " +
                                             std::to_string(g->cells.size())),
                  std::string::npos)
            << e.what();
      }
    }
  }
}

TEST(CoveragePlanner, SameSeedSamePlan) {
  auto g = blankGrid(160, 120);
  fillRect(g, 5, 5, 155, 115, Occupancy::Free);
  fillRect(g, 40, 30, 60, 50, Occupancy::Occupied);
  fillRect(g, 100, 60, 120, 90, Occupancy::Occupied);
  fillRect(g, 60, 80, 70, 115, Occupancy::Occupied);
  CoveragePlanOptions o = quick();
  o.seed = 7;
  o.time_limit_s = 0.0;  // stopped by its generation budget, not the clock
  const CoveragePlan a = planCoverage(g, {}, o);
  const CoveragePlan b = planCoverage(g, {}, o);
  EXPECT_NE(a.tour.termination, "time limit");
  EXPECT_NE(a.termination, "time limit");
  ASSERT_EQ(a.path.size(), b.path.size());
  for (std::size_t i = 0; i < a.path.size(); ++i) EXPECT_EQ(a.path[i], b.path[i]);
  EXPECT_EQ(a.coverage_time_s, b.coverage_time_s);
}

TEST(CoveragePlanner, AMapMostlyUnknownIsPlannedOnTheBoxOfWhatTheRobotReaches) {
  // A room with pillars in a wide unknown margin (the free cells' box: a tenth of the grid), and a
  // free speck and a closed-off room far from it (the reachable cells' box: a part of that box).
  // Planned on the boxes, reported on the map: the same areas, uncovered figures and coverage as
  // the plan on the whole grid, labels in the map's cells. Not the same plan to the bit: the
  // decomposition's rotated sample lattice starts at the grid's corner, so the cells shift by a
  // fraction of a grid cell (measured: 123.2 s on the boxes, 120.0 s on the whole grid).
  auto g = blankGrid(700, 500, 0.05, Occupancy::Unknown);
  g.origin_x = -4.0, g.origin_y = 2.5, g.origin_yaw = 0.2;
  fillRect(g, 300, 200, 300 + 150, 200 + 110, Occupancy::Occupied);
  fillRect(g, 305, 205, 300 + 145, 200 + 105, Occupancy::Free);
  fillRect(g, 340, 230, 360, 250, Occupancy::Occupied);
  fillRect(g, 400, 260, 420, 290, Occupancy::Occupied);
  fillRect(g, 520, 380, 560, 420, Occupancy::Free);  // the closed-off room
  fillRect(g, 250, 150, 252, 152, Occupancy::Free);  // a speck
  CoveragePlanOptions whole = quick();
  whole.crop_to_free_box = false;
  CoveragePlanOptions boxed = quick();
  const CoveragePlan a = planCoverage(g, {}, whole);
  const CoveragePlan b = planCoverage(g, {}, boxed);
  for (const CoveragePlan* p : {&a, &b}) {
    EXPECT_EQ(p->collisions, 0u);
    EXPECT_GE(p->covered_fraction, 0.99);
    EXPECT_EQ(p->width, g.width);
    EXPECT_EQ(p->height, g.height);
    EXPECT_DOUBLE_EQ(p->origin_x, g.origin_x);
    ASSERT_EQ(p->decomposition.label.size(), g.cells.size());
    std::size_t labelled_not_free = 0, labelled = 0;
    for (std::size_t i = 0; i < g.cells.size(); ++i) {
      labelled += p->decomposition.label[i] >= 0;
      labelled_not_free += p->decomposition.label[i] >= 0 && g.cells[i] != Occupancy::Free;
    }
    EXPECT_EQ(labelled_not_free, 0u);
    EXPECT_GT(labelled, 0u);
  }
  // The whole-grid plan checked on itself; the boxed one's figures match it.
  EXPECT_DOUBLE_EQ(b.reachable_area_m2, a.reachable_area_m2);
  EXPECT_DOUBLE_EQ(b.free_area_m2, a.free_area_m2);
  EXPECT_DOUBLE_EQ(b.cspace_area_m2, a.cspace_area_m2);
  EXPECT_NEAR(b.uncovered.disconnected_m2, a.uncovered.disconnected_m2, 1e-9);
  EXPECT_NEAR(b.uncovered.too_narrow_m2, a.uncovered.too_narrow_m2, 1e-9);
  EXPECT_GT(b.uncovered.disconnected_m2 + b.uncovered.too_narrow_m2, 40 * 40 * 0.05 * 0.05);
  EXPECT_NEAR(b.coverage_time_s, a.coverage_time_s, 0.05 * a.coverage_time_s);
  bool cropped = false;
  for (const auto& [name, s] : b.timings) cropped |= name == "crop to the free cells";
  EXPECT_TRUE(cropped);
  for (const auto& [name, s] : a.timings) EXPECT_NE(name, "crop to the free cells");
  // A start outside every free cell is refused as on the whole map.
  CoveragePlanOptions outside = boxed;
  outside.start = Eigen::Vector2d(g.origin_x + 0.3, g.origin_y + 0.3);
  EXPECT_THROW(planCoverage(g, {}, outside), PlanningError);
}

TEST(CoveragePlanner, FullIsNoSlowerThanItsBaselinesOnARoomWithPillars) {
  auto g = blankGrid(200, 120);
  fillRect(g, 5, 5, 195, 115, Occupancy::Free);
  fillRect(g, 40, 30, 60, 50, Occupancy::Occupied);
  fillRect(g, 120, 60, 140, 100, Occupancy::Occupied);
  const double full = planCoverage(g, {}, quick(PlannerVariant::Full)).coverage_time_s;
  const double naive = planCoverage(g, {}, quick(PlannerVariant::NaiveLanes)).coverage_time_s;
  EXPECT_LT(full, naive);
}

TEST(CoveragePlanner, BadOptionsNameTheField) {
  auto g = blankGrid(40, 40);
  fillRect(g, 5, 5, 35, 35, Occupancy::Free);
  CoveragePlanOptions o;
  o.radius = -1;
  try {
    planCoverage(g, {}, o);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("radius"), std::string::npos);
  }
  o = {};
  o.overlap = 1.5;
  EXPECT_THROW(planCoverage(g, {}, o), std::invalid_argument);
  o = {};
  o.start = Eigen::Vector2d(0.1, 0.1);  // cell (2, 2): occupied border
  EXPECT_THROW(planCoverage(g, {}, o), PlanningError);
}

TEST(CoveragePlanner, OutputsCsvJsonAndPng) {
  auto g = blankGrid(100, 80);
  fillRect(g, 5, 5, 95, 75, Occupancy::Free);
  g.origin_x = -2.0;
  g.origin_y = 3.0;
  const CoveragePlanOptions o = quick();
  const CoveragePlan plan = planCoverage(g, {}, o);
  // The path is in the map frame: inside [origin, origin + size].
  for (const auto& p : plan.path) {
    EXPECT_GT(p.x(), -2.0);
    EXPECT_LT(p.x(), -2.0 + 5.0);
    EXPECT_GT(p.y(), 3.0);
    EXPECT_LT(p.y(), 3.0 + 4.0);
  }
  const std::string csv = planCsv(plan);
  std::istringstream lines(csv);
  std::string line;
  std::getline(lines, line);
  EXPECT_EQ(line, "x,y,t");
  std::size_t rows = 0;
  double last_t = -1.0;
  while (std::getline(lines, line)) {
    double x, y, t;
    char c1, c2;
    std::istringstream row(line);
    ASSERT_TRUE(row >> x >> c1 >> y >> c2 >> t) << line;
    EXPECT_GE(t, last_t);
    last_t = t;
    ++rows;
  }
  EXPECT_EQ(rows, plan.path.size());
  EXPECT_NEAR(last_t, plan.coverage_time_s, 1e-3);
  const nlohmann::json j = planReport(plan, o);
  for (const char* key : {"coverage_time_s", "length_m", "turns", "covered_fraction", "collisions", "runtime_s"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["collisions"], 0);
  const auto dir = mapstation::test::freshTempDir("planning_outputs");
  writePlanImage(dir / "plan.png", g, {}, plan);
  EXPECT_GT(std::filesystem::file_size(dir / "plan.png"), 1000u);
  EXPECT_THROW(writePlanImage(dir / "missing" / "plan.png", g, {}, plan), std::runtime_error);
}

TEST(CoveragePlanner, RealHomeMap) {
  MAPSTATION_SHARED_DATA_OR_SKIP(yaml, "gridmaps/giraff_sarmis2/Sarmis2_map_adj.yaml");
  const geometry::OccupancyGrid g = io::readGridMap(yaml);
  const CoveragePlan plan = planCoverage(g, {}, quick());
  EXPECT_EQ(plan.collisions, 0u);
  EXPECT_GE(plan.covered_fraction, 0.99);
  EXPECT_GT(plan.decomposition.cell_count, 3);
  EXPECT_GT(plan.reachable_area_m2, 10.0);
}


TEST(CoveragePlanner, RobotPathCarriesHeadingsAndTheTimeModelSpeeds) {
  // The known rectangle plan (4 lanes along x, joined by 3 short links, square turns): every lane
  // end is a full stop, so the speed is 0 at every vertex; headings follow the segments.
  auto g = blankGrid(140, 60);
  fillRect(g, 10, 10, 130, 50, Occupancy::Free);
  const CoveragePlan plan = planCoverage(g, {}, squareTurns());
  ASSERT_EQ(plan.speed.size(), plan.path.size());
  const std::string csv = planRobotPathCsv(plan);
  std::istringstream lines(csv);
  std::string line;
  std::getline(lines, line);
  EXPECT_EQ(line, "x,y,yaw,speed,t");
  std::vector<std::array<double, 5>> rows;
  while (std::getline(lines, line)) {
    std::array<double, 5> r{};
    char c;
    std::istringstream row(line);
    ASSERT_TRUE(row >> r[0] >> c >> r[1] >> c >> r[2] >> c >> r[3] >> c >> r[4]) << line;
    rows.push_back(r);
  }
  ASSERT_EQ(rows.size(), plan.path.size());
  for (std::size_t i = 0; i + 1 < rows.size(); ++i) {
    const Eigen::Vector2d d = plan.path[i + 1] - plan.path[i];
    EXPECT_NEAR(rows[i][2], std::atan2(d.y(), d.x()), 1e-5) << i;
    EXPECT_NEAR(rows[i][3], 0.0, 1e-9) << "lane ends are full stops";  // every vertex turns 90°
  }
  EXPECT_NEAR(rows.back()[2], rows[rows.size() - 2][2], 1e-9);  // the last keeps its arrival heading
  EXPECT_NEAR(rows.back()[4], plan.coverage_time_s, 1e-3);
  // A straight line with a collinear middle vertex: driven through at the speed the time model
  // reaches there (accelerating from rest over 1 m: sqrt(2 a L) = 0.775 m/s), heading 0.
  CoveragePlan line_plan;
  line_plan.path = {{0, 0}, {1, 0}, {2, 0}};
  const PathTiming timing = timePath(line_plan.path, {});
  line_plan.t = timing.t;
  line_plan.speed = timing.v;
  EXPECT_NEAR(line_plan.speed[1], std::sqrt(2.0 * 0.3 * 1.0), 1e-9);
  const std::string yaml = planRobotPathYaml(line_plan);
  EXPECT_NE(yaml.find("header:\n  frame_id: map\nposes:\n"), std::string::npos);
  EXPECT_NE(yaml.find("position: {x: 1.0000, y: 0.0000, z: 0.0}"), std::string::npos);
  EXPECT_NE(yaml.find("orientation: {x: 0.0, y: 0.0, z: 0.000000, w: 1.000000}"), std::string::npos);
  EXPECT_NE(yaml.find("speed: 0.7746"), std::string::npos);
  std::size_t poses = 0;
  for (std::size_t at = yaml.find("  - header:"); at != std::string::npos; at = yaml.find("  - header:", at + 1)) ++poses;
  EXPECT_EQ(poses, 3u);
}

}  // namespace
}  // namespace mapstation::planning
