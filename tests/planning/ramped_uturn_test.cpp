// Ramped U-turns (ramped_uturn.hpp): the shape (chords below the stop angle, a half turn that
// ends on the next lane), faster on the time model than a half circle or two rounded quarter
// circles between the same lanes, and in a room whose lanes end at the walls every U-turn of a
// sweep is ramped: no stop, nothing outside the configuration space, the room still covered.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "mapstation/planning/cell_sweeps.hpp"
#include "mapstation/planning/configuration_space.hpp"
#include "mapstation/planning/corner_rounding.hpp"
#include "mapstation/planning/coverage_check.hpp"
#include "mapstation/planning/ramped_uturn.hpp"
#include "planning_test_maps.hpp"

namespace mapstation::planning {
namespace {

using Vec = Eigen::Vector2d;

double turnDeg(const Vec& a, const Vec& b) {
  return std::acos(std::clamp(a.dot(b) / (a.norm() * b.norm()), -1.0, 1.0)) * 180.0 / M_PI;
}

// A lane of `len` m up x = 0 to y = 0, `turn` (from (0, 0) to (gap, 0)), a lane back down x = gap.
std::vector<Vec> laneTurnLane(const std::vector<Vec>& turn, double gap, double len = 10.0) {
  std::vector<Vec> p = {{0.0, -len}};
  p.insert(p.end(), turn.begin(), turn.end());
  p.emplace_back(gap, -len);
  return p;
}

// A circular arc from `from` about `centre` by `angle` (rad, negative: clockwise) in 4° chords.
std::vector<Vec> arc(const Vec& from, const Vec& centre, double angle) {
  const int n = static_cast<int>(std::ceil(std::abs(angle) / (4.0 * M_PI / 180.0)));
  std::vector<Vec> out;
  const Vec u = from - centre;
  for (int k = 0; k <= n; ++k) {
    const double t = angle * k / n;
    out.push_back(centre + Vec(std::cos(t) * u.x() - std::sin(t) * u.y(), std::sin(t) * u.x() + std::cos(t) * u.y()));
  }
  return out;
}

TEST(RampedUTurn, ShapeTurnsByHalfACircleInChordsBelowTheStopAngle) {
  const KinematicLimits limits;  // 1 m/s, 0.3 m/s², 5°
  const RampedUTurnOptions o;
  const RampedUTurnShape s = rampedUTurnShape(0.5, limits, o);
  ASSERT_GE(s.points.size(), 10u);
  EXPECT_NEAR((s.points.front() - Vec(0.0, 0.0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((s.points.back() - Vec(0.5, 0.0)).norm(), 0.0, 1e-12);
  const double first_chord_deg =
      std::atan2((s.points[1] - s.points[0]).x(), (s.points[1] - s.points[0]).y()) * 180.0 / M_PI;
  EXPECT_LT(first_chord_deg, o.chord_turn_deg);  // the join with the straight lane below the stop angle
  double total = 0.0, top = -1.0;
  for (std::size_t k = 1; k + 1 < s.points.size(); ++k) {
    const double t = turnDeg(s.points[k] - s.points[k - 1], s.points[k + 1] - s.points[k]);
    EXPECT_LT(t, o.chord_turn_deg + 1e-6) << "vertex " << k;
    total += t;
  }
  for (std::size_t k = 1; k < s.points.size(); ++k) {
    EXPECT_GE((s.points[k] - s.points[k - 1]).norm(), o.min_chord_m - 1e-9) << "chord " << k;
    top = std::max(top, s.points[k].y());
  }
  EXPECT_NEAR(total + 2.0 * first_chord_deg, 180.0, 1e-6);
  EXPECT_NEAR(top, s.depth, 1e-12);
  // Deeper than a half circle between the lanes (it starts wide, at speed) but well inside a lane.
  EXPECT_GT(s.depth, 0.3);
  EXPECT_LT(s.depth, 0.6);
  // Symmetric about the middle of the gap.
  for (std::size_t k = 0; k < s.points.size(); ++k) {
    const Vec& m = s.points[s.points.size() - 1 - k];
    EXPECT_NEAR(s.points[k].x() + m.x(), 0.5, 1e-9);
    EXPECT_NEAR(s.points[k].y(), m.y(), 1e-9);
  }
  // Too narrow for the tightest radius the chords allow: no shape.
  EXPECT_TRUE(rampedUTurnShape(0.2, limits, o).points.empty());
}

TEST(RampedUTurn, FasterOnTheTimeModelThanAHalfCircleOrTwoQuarterCircles) {
  const KinematicLimits limits;
  const double gap = 0.5;
  const RampedUTurnShape ramped = rampedUTurnShape(gap, limits);
  const PathTiming t_ramped = timePath(laneTurnLane(ramped.points, gap), limits);
  // A half circle over the gap (the fastest constant-radius turn between the lanes).
  const PathTiming t_half = timePath(laneTurnLane(arc({0.0, 0.0}, {gap / 2.0, 0.0}, -M_PI), gap), limits);
  // What the corner rounding makes of a square turn at a wall (two quarter circles of 0.18 m).
  std::vector<Vec> quarters = arc({0.0, 0.0}, {0.18, 0.0}, -M_PI / 2.0);
  const std::vector<Vec> second = arc({gap - 0.18, 0.18}, {gap - 0.18, 0.0}, -M_PI / 2.0);
  quarters.insert(quarters.end(), second.begin(), second.end());
  const PathTiming t_quarters = timePath(laneTurnLane(quarters, gap), limits);
  EXPECT_EQ(t_ramped.sharp_turns, 0);
  EXPECT_EQ(t_half.sharp_turns, 0);
  EXPECT_EQ(t_quarters.sharp_turns, 0);
  // Measured: 27.29 s ramped, 27.84 s half circle, 28.08 s quarter circles.
  EXPECT_LT(t_ramped.total_time, t_half.total_time - 0.4);
  EXPECT_LT(t_ramped.total_time, t_quarters.total_time - 0.6);
}

// A room of `width` x 90 cells at 5 cm with a 5-cell wall, its configuration space and the lanes
// along y (0.5 m apart) over all of it.
struct RoomLanes {
  ConfigurationSpace cs;
  CellLanes lanes;
};
RoomLanes roomLanes(int width) {
  auto g = test::blankGrid(width, 90);
  test::fillRect(g, 5, 5, width - 5, 85, geometry::Occupancy::Free);
  RoomLanes out{buildConfigurationSpace(g, {}, 0.25, std::nullopt), {}};
  const ConfigurationSpace& cs = out.cs;
  std::vector<Eigen::Vector2i> pixels;
  for (int y = 0; y < cs.reachable.height; ++y)
    for (int x = 0; x < cs.reachable.width; ++x)
      if (cs.reachable.on(x, y)) pixels.emplace_back(x, y);
  out.lanes = computeLanes(pixels, [&](int x, int y) { return cs.reachable.on(x, y); }, M_PI / 2.0, 0.5, cs.resolution);
  return out;
}

TEST(RampedUTurn, LanesEndingAtTheWallsOfARoomTurnWithoutAStop) {
  // A 6 m x 4 m room at 5 cm: lanes along y end at the walls, where no half circle fits beyond.
  const RoomLanes room = roomLanes(130);
  const ConfigurationSpace& cs = room.cs;
  const CellLanes& lanes = room.lanes;
  ASSERT_EQ(lanes.lanes.size(), 12u);  // 5.5 m of configuration space across, lanes under 0.5 m apart
  GridPaths paths(cs.reachable, cs.resolution);
  const KinematicLimits limits;
  const std::vector<Sweep> sweeps = sweepVariants(0, lanes, paths, limits, 0.5);
  ASSERT_EQ(sweeps.size(), 4u);
  for (const Sweep& s : sweeps) {
    const PathTiming t = timePath(s.path, limits);
    EXPECT_EQ(t.sharp_turns, 0) << "variant " << s.variant;
    for (std::size_t k = 1; k < s.path.size(); ++k) ASSERT_TRUE(paths.lineOfSight(s.path[k - 1], s.path[k]));
    // Eleven U-turns, each about 2.8 s over driving its length at v_max (two quarter circles: ~4 s).
    const double straight = s.length / limits.v_max + 2.0 * limits.v_max / limits.a_max;
    EXPECT_LT(s.time, straight + 11 * 3.0) << "variant " << s.variant;
    SweptDisc disc(cs.reachable.width, cs.reachable.height, cs.resolution, cs.radius + 0.5 * cs.resolution);
    const double covered = static_cast<double>(disc.addPath(s.path, cs.reachable)) / cs.reachable_cells;
    EXPECT_GT(covered, 0.995) << "variant " << s.variant;
  }
}

TEST(RampedUTurn, AFirstVariantSlowerThanTheGiveUpTimeLeavesOutTheVariantsWithOtherLinks) {
  // The planner's prescreen (sweep_variant_margin): when the first sweep built is already slower
  // than the caller keeps, the other start corner's pair is not built; what is returned is the
  // first sweep and its reverse, as the full call gives them.
  for (const int width : {130, 120}) {
    const RoomLanes room = roomLanes(width);
    const ConfigurationSpace& cs = room.cs;
    GridPaths paths(cs.reachable, cs.resolution);
    const KinematicLimits limits;
    const std::vector<Sweep> all = sweepVariants(0, room.lanes, paths, limits, 0.5);
    ASSERT_EQ(all.size(), 4u);
    bool gave_up = false;
    const std::vector<Sweep> early =
        sweepVariants(0, room.lanes, paths, limits, 0.5, 0, nullptr, 0.9 * all[0].time, &gave_up);
    EXPECT_TRUE(gave_up);
    ASSERT_EQ(early.size(), 2u) << width;
    const int twin = room.lanes.lanes.size() % 2 == 0 ? 1 : 3;  // variant 0 driven backwards
    EXPECT_EQ(early[0].variant, 0);
    EXPECT_EQ(early[1].variant, twin);
    for (const Sweep& e : early) {
      const Sweep* same = nullptr;
      for (const Sweep& a : all)
        if (a.variant == e.variant) same = &a;
      ASSERT_NE(same, nullptr);
      EXPECT_EQ(e.time, same->time);
      EXPECT_EQ(e.path, same->path);
    }
    // A give-up time the first sweep is within changes nothing.
    const std::vector<Sweep> kept = sweepVariants(0, room.lanes, paths, limits, 0.5, 0, nullptr, all[0].time, &gave_up);
    EXPECT_FALSE(gave_up);
    ASSERT_EQ(kept.size(), 4u);
    for (std::size_t i = 0; i < kept.size(); ++i) EXPECT_EQ(kept[i].path, all[i].path);
  }
}

TEST(RampedUTurn, TwoOfTheFourVariantsAreTheOtherTwoDrivenBackwards) {
  // 12 lanes (even): variant 1 is variant 0 reversed, 3 is 2 reversed; 11 lanes (odd): 3 is 0
  // reversed, 2 is 1 reversed. Same time (the time model is the same both ways), same length.
  for (const int width : {130, 120}) {
    const RoomLanes room = roomLanes(width);
    const ConfigurationSpace& cs = room.cs;
    const CellLanes& lanes = room.lanes;
    const bool even = lanes.lanes.size() % 2 == 0;
    EXPECT_EQ(lanes.lanes.size(), width == 130 ? 12u : 11u);
    GridPaths paths(cs.reachable, cs.resolution);
    const KinematicLimits limits;
    const std::vector<Sweep> sweeps = sweepVariants(0, lanes, paths, limits, 0.5);
    ASSERT_EQ(sweeps.size(), 4u);
    const auto byVariant = [&](int v) -> const Sweep& {
      for (const Sweep& s : sweeps)
        if (s.variant == v) return s;
      ADD_FAILURE() << "no variant " << v;
      return sweeps.front();
    };
    for (const auto& [twin, of] : even ? std::vector<std::pair<int, int>>{{1, 0}, {3, 2}}
                                       : std::vector<std::pair<int, int>>{{3, 0}, {2, 1}}) {
      const Sweep& a = byVariant(twin);
      const Sweep& b = byVariant(of);
      ASSERT_EQ(a.path.size(), b.path.size()) << width;
      for (std::size_t k = 0; k < a.path.size(); ++k) ASSERT_EQ(a.path[k], b.path[b.path.size() - 1 - k]);
      EXPECT_DOUBLE_EQ(a.time, b.time);
      EXPECT_NEAR(timePath(a.path, limits).total_time, a.time, 1e-9 * a.time);
      EXPECT_DOUBLE_EQ(a.length, b.length);
    }
    // The other two differ: they start at the other side of the cell.
    EXPECT_NE(byVariant(0).path.front(), byVariant(even ? 2 : 1).path.front());
  }
}

}  // namespace
}  // namespace mapstation::planning
