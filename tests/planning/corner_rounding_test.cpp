// Rounded corners (corner_rounding.hpp): an arc where the free space allows, the corner kept
// where it does not, chords below the stop angle, the ends fixed, the time model faster.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "mapstation/planning/corner_rounding.hpp"

namespace {

using namespace mapstation::planning;
using Vec = Eigen::Vector2d;

double maxTurnDeg(const std::vector<Vec>& p) {
  double worst = 0.0;
  for (std::size_t i = 1; i + 1 < p.size(); ++i) {
    const Vec a = p[i] - p[i - 1], b = p[i + 1] - p[i];
    worst = std::max(worst, std::acos(std::clamp(a.dot(b) / (a.norm() * b.norm()), -1.0, 1.0)) * 180.0 / M_PI);
  }
  return worst;
}

Mask openSpace(int w, int h) { return Mask(w, h, 1); }

TEST(CornerRounding, RightAngleInOpenSpaceBecomesAnArc) {
  const Mask free = openSpace(200, 200);  // 10 m x 10 m at 5 cm
  GridPaths paths(free, 0.05);
  std::vector<Vec> path = {{1.0, 1.0}, {5.0, 1.0}, {5.0, 5.0}};
  const std::vector<Vec> before = path;
  std::vector<std::uint8_t> flags = {0, 1, 0};
  const CornerRoundingOptions o;
  const CornerRoundingResult r = roundCorners(path, &flags, paths, {}, o);
  EXPECT_EQ(r.rounded, 1u);
  ASSERT_EQ(flags.size(), path.size());
  EXPECT_EQ(path.front(), before.front());
  EXPECT_EQ(path.back(), before.back());
  EXPECT_LT(maxTurnDeg(path), o.max_chord_turn_deg + 1e-6);
  // The arc passes within the allowed deviation of the corner it replaces.
  double nearest = 1e9;
  for (const Vec& p : path) nearest = std::min(nearest, (p - before[1]).norm());
  EXPECT_LE(nearest, o.max_deviation_m + 0.01);
  const PathTiming square = timePath(before, {}), round = timePath(path, {});
  EXPECT_EQ(square.sharp_turns, 1);
  EXPECT_EQ(round.sharp_turns, 0);
  EXPECT_LT(round.total_time, square.total_time);
  EXPECT_EQ(r.new_index.size(), before.size());
  EXPECT_EQ(r.new_index.front(), 0u);
  EXPECT_EQ(r.new_index.back(), path.size() - 1);
}

TEST(CornerRounding, CornerAroundAnObstacleStaysWhenNoArcIsFree) {
  // The path turns around the corner of a blocked square: every arc would cut into it.
  Mask free = openSpace(200, 200);
  for (int y = 0; y < 100; ++y)
    for (int x = 101; x < 200; ++x) free.at(x, y) = 0;
  GridPaths paths(free, 0.05);
  std::vector<Vec> path = {{5.025, 1.0}, {5.025, 5.025}, {9.0, 5.025}};  // hugging the block's corner
  ASSERT_TRUE(paths.lineOfSight(path[0], path[1]) && paths.lineOfSight(path[1], path[2]));
  const std::vector<Vec> before = path;
  const CornerRoundingResult r = roundCorners(path, nullptr, paths, {});
  EXPECT_EQ(r.rounded, 0u);
  EXPECT_EQ(path, before);
}

TEST(CornerRounding, OnlyTheGivenRangeIsRounded) {
  const Mask free = openSpace(200, 200);
  GridPaths paths(free, 0.05);
  std::vector<Vec> path = {{1, 1}, {5, 1}, {5, 5}, {1, 5}, {1, 8}};
  const std::vector<Vec> before = path;
  const CornerRoundingResult r = roundCorners(path, nullptr, paths, {}, {}, 3);  // from vertex 3 on
  EXPECT_EQ(r.rounded, 1u);
  EXPECT_EQ(path[1], before[1]);
  EXPECT_EQ(path[2], before[2]);
  EXPECT_EQ(r.new_index[2], 2u);
  EXPECT_EQ(timePath(path, {}).sharp_turns, 2);
}

TEST(CornerRounding, ARunOfGentleStepsBecomesOneArc) {
  // A detour made of short steps turning the same way (a string-pulled grid path around a
  // pillar's side): each step is too short for an arc of its own, together they make one.
  const Mask free = openSpace(200, 200);
  GridPaths paths(free, 0.05);
  std::vector<Vec> path = {{1, 1}, {5, 1}, {5.05, 1.02}, {5.09, 1.06}, {5.11, 1.11}, {5.11, 5}};
  const std::vector<Vec> before = path;
  const CornerRoundingResult r = roundCorners(path, nullptr, paths, {});
  EXPECT_GE(r.rounded, 1u);
  EXPECT_LT(timePath(path, {}).sharp_turns, timePath(before, {}).sharp_turns);
  EXPECT_LT(timePath(path, {}).total_time, timePath(before, {}).total_time);
}

}  // namespace
