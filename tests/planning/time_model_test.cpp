// The rest-to-rest time model against hand-computed values (a_max 0.3 m/s², v_max 1 m/s).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "mapstation/planning/time_model.hpp"

namespace mapstation::planning {
namespace {

TEST(TimeModel, ShortSegmentNeverReachesVmax) {
  // 1 m < v²/a = 3.33 m: triangular profile, t = 2·sqrt(L / a).
  EXPECT_NEAR(restToRestTime(1.0, {}), 2.0 * std::sqrt(1.0 / 0.3), 1e-12);
  EXPECT_NEAR(restToRestTime(1.0, {}), 3.6514837167, 1e-9);
}

TEST(TimeModel, LongSegmentCruises) {
  // t = L / v + v / a: 10 m in 10 + 3.333 s.
  EXPECT_NEAR(restToRestTime(10.0, {}), 10.0 + 1.0 / 0.3, 1e-12);
  // Exactly v²/a: both formulas agree.
  EXPECT_NEAR(restToRestTime(1.0 / 0.3, {}), 2.0 / 0.3, 1e-9);
  EXPECT_EQ(restToRestTime(0.0, {}), 0.0);
}

TEST(TimeModel, SegmentWithEntryAndExitSpeeds) {
  KinematicLimits lim;
  // At v_max on both ends: pure cruise.
  EXPECT_NEAR(segmentTime(5.0, 1.0, 1.0, lim), 5.0, 1e-12);
  // From rest to v_max over exactly v²/2a = 1.667 m: t = v / a.
  EXPECT_NEAR(segmentTime(1.0 / 0.6, 0.0, 1.0, lim), 1.0 / 0.3, 1e-9);
}

TEST(TimeModel, SharpTurnIsAFullStop) {
  // Two 10 m legs at a right angle: two rest-to-rest segments.
  const PathTiming t = timePath({{0, 0}, {10, 0}, {10, 10}}, {});
  EXPECT_NEAR(t.total_time, 2.0 * (10.0 + 1.0 / 0.3), 1e-9);
  EXPECT_NEAR(t.length, 20.0, 1e-12);
  EXPECT_EQ(t.sharp_turns, 1);
  ASSERT_EQ(t.t.size(), 3u);
  EXPECT_NEAR(t.t[1], 10.0 + 1.0 / 0.3, 1e-9);
}

TEST(TimeModel, CollinearAndGentleVerticesDoNotStop) {
  // A straight 20 m run split in two: one segment of 20 m.
  EXPECT_NEAR(timePath({{0, 0}, {10, 0}, {20, 0}}, {}).total_time, 20.0 + 1.0 / 0.3, 1e-9);
  // A 4° bend (below the checker's 5°) between 10 m legs: curvature 4°/10 m allows
  // sqrt(0.3/0.00698) = 6.6 m/s > v_max, so it is driven at full speed.
  const double a = 4.0 * M_PI / 180.0;
  const PathTiming t = timePath({{0, 0}, {10, 0}, {10 + 10 * std::cos(a), 10 * std::sin(a)}}, {});
  EXPECT_EQ(t.sharp_turns, 0);
  EXPECT_NEAR(t.total_time, 20.0 + 1.0 / 0.3, 1e-9);
}

TEST(TimeModel, BendSpeedLimitBindsOnAShortLeg) {
  // 10 m, a 19° bend, 1 m, a -19° bend, 10 m (v_max 5 so only a_max and the bends limit; sharp
  // turns from 20°). Each bend: curvature 19° / 5.5 m (the mean of its legs), so at most
  // vb = sqrt(a / κ) = 2.23 m/s there; both bends are reachable faster (2.45 m/s after 10 m), so vb
  // binds at both.
  KinematicLimits lim;
  lim.v_max = 5.0;
  lim.sharp_turn_deg = 20.0;
  const double a = 19.0 * M_PI / 180.0;
  const Eigen::Vector2d p1(10, 0), p2 = p1 + Eigen::Vector2d(std::cos(a), std::sin(a)), p3 = p2 + Eigen::Vector2d(10, 0);
  const PathTiming t = timePath({{0, 0}, p1, p2, p3}, lim);
  const double vb = std::sqrt(0.3 / (a / 5.5));
  // Leg of 10 m from rest to vb: triangular with peak sqrt((2 a L + vb²) / 2); time (2 vp - vb) / a.
  const double t_long = (2.0 * std::sqrt((2.0 * 0.3 * 10.0 + vb * vb) / 2.0) - vb) / 0.3;
  // 1 m from vb to vb: peak sqrt((2 a L + 2 vb²) / 2); time (2 vp - 2 vb) / a.
  const double t_short = (2.0 * std::sqrt((2.0 * 0.3 * 1.0 + 2.0 * vb * vb) / 2.0) - 2.0 * vb) / 0.3;
  EXPECT_EQ(t.sharp_turns, 0);
  EXPECT_NEAR(t.total_time, 2.0 * t_long + t_short, 1e-9);
  // Slower than driving it straight, faster than stopping at both bends.
  EXPECT_GT(t.total_time, restToRestTime(21.0, lim));
  EXPECT_LT(t.total_time, 2.0 * restToRestTime(10.0, lim) + restToRestTime(1.0, lim));
}

TEST(TimeModel, RepeatedVerticesTakeNoTime) {
  const PathTiming t = timePath({{0, 0}, {0, 0}, {1, 0}, {1, 0}}, {});
  EXPECT_NEAR(t.total_time, 2.0 * std::sqrt(1.0 / 0.3), 1e-12);
  EXPECT_EQ(t.t[1], 0.0);
  EXPECT_NEAR(t.t[3], t.total_time, 1e-12);
}

TEST(TimeModel, ValidateNamesTheField) {
  KinematicLimits lim;
  lim.v_max = 0.0;
  EXPECT_NE(lim.validate().find("v_max"), std::string::npos);
  lim = {};
  lim.a_max = -1.0;
  EXPECT_NE(lim.validate().find("a_max"), std::string::npos);
  EXPECT_TRUE(KinematicLimits{}.validate().empty());
}

// The model written out plainly (an arc cosine at every vertex): timePath skips the arc cosine
// where the cosine alone decides (straight and sharp joints) and must give exactly these numbers.
double plainTotalTime(const std::vector<Eigen::Vector2d>& path, const KinematicLimits& lim, int& sharp_turns) {
  std::vector<Eigen::Vector2d> p;
  for (const auto& q : path) if (p.empty() || (q - p.back()).norm() > 1e-9) p.push_back(q);
  const std::size_t m = p.size();
  sharp_turns = 0;
  if (m < 2) return 0.0;
  std::vector<double> seg(m - 1), v(m, lim.v_max);
  for (std::size_t k = 0; k + 1 < m; ++k) seg[k] = (p[k + 1] - p[k]).norm();
  v[0] = v[m - 1] = 0.0;
  const double sharp = lim.sharp_turn_deg * M_PI / 180.0;
  for (std::size_t k = 1; k + 1 < m; ++k) {
    const Eigen::Vector2d a = p[k] - p[k - 1], b = p[k + 1] - p[k];
    const double turn = std::acos(std::clamp(a.dot(b) / (a.norm() * b.norm()), -1.0, 1.0));
    if (turn > sharp) {
      v[k] = 0.0;
      ++sharp_turns;
    } else if (turn > 1e-6) {
      v[k] = std::min(lim.v_max, std::sqrt(lim.a_max / (turn / (0.5 * (seg[k - 1] + seg[k])))));
    }
  }
  for (std::size_t k = 1; k < m; ++k) v[k] = std::min(v[k], std::sqrt(v[k - 1] * v[k - 1] + 2.0 * lim.a_max * seg[k - 1]));
  for (std::size_t k = m - 1; k-- > 0;) v[k] = std::min(v[k], std::sqrt(v[k + 1] * v[k + 1] + 2.0 * lim.a_max * seg[k]));
  double t = 0.0;
  for (std::size_t k = 0; k + 1 < m; ++k) t += segmentTime(seg[k], v[k], v[k + 1], lim);
  return t;
}

TEST(TimeModel, EqualsThePlainFormulaAtEveryKindOfJoint) {
  // Random polylines whose joints are straight, nearly straight (turns around the 1e-6 rad
  // threshold), gentle, just below and above the sharp-turn threshold, and sharp.
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double sharp = 5.0 * M_PI / 180.0;
  const std::vector<double> turns = {0.0, 5e-7, 1e-6, 2e-6, 1e-3, 4.0 * M_PI / 180.0, sharp - 1e-10, sharp + 1e-10,
                                     0.3, M_PI / 2.0, M_PI - 1e-3};
  for (int run = 0; run < 200; ++run) {
    std::vector<Eigen::Vector2d> path{{0.0, 0.0}};
    double heading = 2.0 * M_PI * u(rng);
    for (int k = 0; k < 30; ++k) {
      const double turn = turns[static_cast<std::size_t>(u(rng) * turns.size()) % turns.size()];
      heading += u(rng) < 0.5 ? turn : -turn;
      const double len = 0.05 + 3.0 * u(rng);
      path.push_back(path.back() + len * Eigen::Vector2d(std::cos(heading), std::sin(heading)));
      if (u(rng) < 0.05) path.push_back(path.back());  // a repeated vertex
    }
    int sharp_turns = 0;
    const double expected = plainTotalTime(path, {}, sharp_turns);
    const PathTiming t = timePath(path, {});
    EXPECT_EQ(t.total_time, expected) << "run " << run;
    EXPECT_EQ(t.sharp_turns, sharp_turns) << "run " << run;
    EXPECT_EQ(pathTime(path, {}), expected) << "run " << run;
  }
}

}  // namespace
}  // namespace mapstation::planning
