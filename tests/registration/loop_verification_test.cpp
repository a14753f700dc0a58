// Ranking along the trajectory (same revisit, non-maximum suppression) and the pairwise
// consistency check (PCM) on a synthetic two-lap drive with drifting odometry: a wrong loop among
// correct ones is rejected, a lone loop is checked against the odometry, two loops that disagree
// are both left unverified.
#include <gtest/gtest.h>

#include <cmath>

#include "garage_scan.hpp"
#include "mapstation/registration/loop_consistency.hpp"
#include "mapstation/registration/loop_ranking.hpp"

namespace reg = mapstation::registration;
namespace mt = mapstation::test;
using mapstation::geometry::Pose3;

namespace {

// Two laps of a 10 m circle, 100 poses per lap (0.63 m apart, 1 s apart). The odometry drifts:
// each step is 0.5 % too long and turns 0.02 deg too much.
struct Laps {
  std::vector<Pose3> truth, odometry;
  std::vector<reg::TrackPosition> track;
};

Laps laps() {
  Laps l;
  const int n = 200;
  Pose3 odo = Pose3::Identity();
  for (int k = 0; k < n; ++k) {
    const double a = 2.0 * M_PI * k / 100.0;
    Pose3 p = Pose3::Identity();
    p.translation() = Eigen::Vector3d(10.0 * std::sin(a), 10.0 * (1.0 - std::cos(a)), 0.0);
    p.linear() = Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    if (k > 0) {
      Pose3 step = l.truth.back().inverse() * p;
      step.translation() *= 1.005;
      step.linear() = Eigen::AngleAxisd(0.02 * M_PI / 180.0, Eigen::Vector3d::UnitZ()).toRotationMatrix() * step.linear();
      odo = odo * step;
    }
    l.truth.push_back(p);
    l.odometry.push_back(odo);
  }
  std::vector<double> times(n);
  for (int k = 0; k < n; ++k) times[static_cast<std::size_t>(k)] = k;
  l.track = reg::trackPositions(l.odometry, times);
  return l;
}

reg::LoopToCheck trueLoop(const Laps& l, std::size_t i, std::size_t j) {
  return {i, j, l.truth[i].inverse() * l.truth[j], 0.8};
}

}  // namespace

TEST(LoopRanking, SameRevisitNeedsBothEndsNear) {
  const std::vector<reg::TrackPosition> track{{0, 0}, {1, 1}, {2, 2}, {50, 50}, {51, 51}, {90, 90}, {NAN, 91}};
  EXPECT_TRUE(reg::sameRevisit({0, 3}, {1, 4}, track, 5.0, 3.0));
  EXPECT_FALSE(reg::sameRevisit({0, 3}, {1, 5}, track, 5.0, 3.0));  // later ends 40 s apart
  EXPECT_FALSE(reg::sameRevisit({0, 5}, {3, 5}, track, 5.0, 3.0));  // earlier ends apart
  // An unknown time falls back to the driven path.
  EXPECT_TRUE(reg::nearAlongTrack(track[5], track[6], 0.0, 3.0));
  EXPECT_FALSE(reg::nearAlongTrack(track[5], track[6], 100.0, 0.5));
}

TEST(LoopRanking, SuppressionKeepsTheBestPerRevisit) {
  std::vector<reg::TrackPosition> track;
  for (int k = 0; k < 100; ++k) track.push_back({static_cast<double>(k), 0.5 * k});
  // Three pairs of the revisit 0..2 -> 50..52, two of 10 -> 80, one of 30 -> 60.
  const std::vector<reg::TrackPair> pairs{{0, 50}, {1, 51}, {2, 52}, {10, 80}, {11, 81}, {30, 60}};
  const std::vector<double> rank{0.6, 0.9, 0.7, 0.5, 0.4, 0.1};
  EXPECT_EQ(reg::suppressSameRevisit(pairs, rank, track, 5.0, 3.0), (std::vector<std::size_t>{1, 3, 5}));
  EXPECT_EQ(reg::suppressSameRevisit(pairs, rank, track, 5.0, 3.0, 2), (std::vector<std::size_t>{1, 2, 3, 4, 5}));
  // Windows of zero: every pair is its own revisit.
  EXPECT_EQ(reg::suppressSameRevisit(pairs, rank, track, 0.0, 0.0).size(), pairs.size());
}

TEST(LoopConsistency, CorrectLoopsAgreeAcrossTheDrift) {
  const Laps l = laps();
  for (const std::size_t a : {10u, 20u, 30u}) {
    for (const std::size_t b : {15u, 25u, 35u}) {
      const auto c = reg::checkLoopPair(trueLoop(l, a, a + 100), trueLoop(l, b, b + 100), l.odometry, l.track, {});
      EXPECT_TRUE(c.consistent()) << a << "/" << b << ": " << c.error_m << " m, " << c.error_deg << " deg";
    }
  }
}

TEST(LoopConsistency, AWrongLoopAmongCorrectOnesIsRejected) {
  const Laps l = laps();
  std::vector<reg::LoopToCheck> loops;
  for (const std::size_t i : {5u, 12u, 20u, 28u, 36u}) loops.push_back(trueLoop(l, i, i + 100));
  // 7.5 deg and 0.4 m off (the real sequence's bad proposal), with a better score than the rest.
  reg::LoopToCheck wrong = trueLoop(l, 16, 116);
  wrong.T_from_to = wrong.T_from_to * mt::randomPose(7.5, 0.4, 5);
  wrong.score = 0.95;
  loops.insert(loops.begin() + 2, wrong);
  const auto v = reg::verifyLoopConsistency(loops, l.odometry, l.track, {});
  ASSERT_EQ(v.size(), loops.size());
  for (std::size_t k = 0; k < loops.size(); ++k) {
    if (k == 2) {
      EXPECT_FALSE(v[k].consistent);
      EXPECT_EQ(v[k].kind, "inconsistent");
      EXPECT_NE(v[k].reason.find("largest consistent set (5 loops"), std::string::npos) << v[k].reason;
    } else {
      EXPECT_TRUE(v[k].consistent) << k << ": " << v[k].reason;
      EXPECT_EQ(v[k].partners, 4u);
      EXPECT_EQ(v[k].kind, "consistent");
    }
  }
}

TEST(LoopConsistency, ALoneLoopIsCheckedAgainstTheOdometry) {
  const Laps l = laps();
  // 100 steps: the odometry has drifted by 2 deg and 0.3 m, within 2 % of 63 m.
  auto v = reg::verifyLoopConsistency({trueLoop(l, 20, 120)}, l.odometry, l.track, {});
  ASSERT_EQ(v.size(), 1u);
  EXPECT_TRUE(v[0].consistent) << v[0].reason;
  EXPECT_EQ(v[0].kind, "odometry");
  reg::LoopToCheck wrong = trueLoop(l, 20, 120);
  wrong.T_from_to.translation() += Eigen::Vector3d(3.0, 0.0, 0.0);  // beyond 0.02 * 63 + 0.3 m
  v = reg::verifyLoopConsistency({wrong}, l.odometry, l.track, {});
  EXPECT_FALSE(v[0].consistent);
  EXPECT_EQ(v[0].kind, "odometry-disagrees");
  // Two loops that disagree: odometry cannot tell which is right, neither is verified.
  v = reg::verifyLoopConsistency({trueLoop(l, 20, 120), wrong}, l.odometry, l.track, {});
  EXPECT_FALSE(v[0].consistent);
  EXPECT_FALSE(v[1].consistent);
  EXPECT_EQ(v[0].kind, "no-partner");
  EXPECT_TRUE(reg::verifyLoopConsistency({}, l.odometry, l.track, {}).empty());
}

TEST(LoopConsistency, LookAlikesOfASymmetricPlaceAgreeWithEachOtherButNotWithTheOdometry) {
  const Laps l = laps();
  // A building symmetric under a half turn about the circle's centre: each look-alike match maps
  // the later scan onto the place opposite its true revisit, turned by 180 degrees. Two such
  // matches agree with each other (the symmetry is global), each claims a 20 m, 180 degree drift.
  Pose3 half_turn = Pose3::Identity();
  half_turn.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  half_turn.translation() = Eigen::Vector3d(0.0, 20.0, 0.0);  // about (0, 10), the centre
  const auto lookAlike = [&](std::size_t i, std::size_t j) {
    return reg::LoopToCheck{i, j, l.truth[i].inverse() * half_turn * l.truth[j], 0.9};
  };
  const std::vector<reg::LoopToCheck> loops = {lookAlike(10, 110), lookAlike(40, 140), trueLoop(l, 70, 170),
                                               trueLoop(l, 20, 120)};
  EXPECT_TRUE(reg::checkLoopPair(loops[0], loops[1], l.odometry, l.track, {}).consistent());
  const auto verdicts = reg::verifyLoopConsistency(loops, l.odometry, l.track, {});
  EXPECT_FALSE(verdicts[0].consistent);
  EXPECT_FALSE(verdicts[1].consistent);
  EXPECT_EQ(verdicts[0].kind, "odometry-disagrees");
  EXPECT_NE(verdicts[0].reason.find("implausible"), std::string::npos) << verdicts[0].reason;
  EXPECT_TRUE(verdicts[2].consistent) << verdicts[2].reason;
  EXPECT_TRUE(verdicts[3].consistent) << verdicts[3].reason;
}

TEST(LoopConsistency, BadInputThrows) {
  const Laps l = laps();
  reg::LoopConsistencyOptions o;
  o.floor_m = 0.0;
  EXPECT_THROW(reg::verifyLoopConsistency({}, l.odometry, l.track, o), std::invalid_argument);
  EXPECT_THROW(reg::verifyLoopConsistency({{0, 500, Pose3::Identity(), 0.0}}, l.odometry, l.track, {}), std::invalid_argument);
}
