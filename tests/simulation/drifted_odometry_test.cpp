// The drifted odometry of `mapstation simulate --drifted-odometry`: deterministic for a seed,
// truth at scale 0, about 1 m ATE (SE(3)-aligned) after 180 s of the garage drive, and smooth:
// over any 10 m the error stays within 2 % and 1 deg, as a real odometry's.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <stdexcept>

#include "mapstation/evaluation/absolute_error.hpp"
#include "mapstation/evaluation/alignment.hpp"
#include "mapstation/evaluation/relative_error.hpp"
#include "mapstation/simulation/drifted_odometry.hpp"
#include "mapstation/simulation/scenario.hpp"
#include "mapstation/simulation/trajectory.hpp"

namespace ms = mapstation::simulation;
namespace ev = mapstation::evaluation;
using mapstation::geometry::Trajectory;

namespace {

// The garage walk at the scan rate (10 Hz), as ground_truth/scan_poses.tum holds it.
Trajectory garageScanPoses(double duration) {
  const ms::Scenario scenario = ms::loadScenario(ms::scenarioPath(ms::findAssetsDir(), "garage"));
  const ms::SimulatedTrajectory trajectory(scenario.trajectory);
  Trajectory poses;
  for (double t = 0.1; t <= duration + 1e-9; t += 0.1) poses.push_back({t, trajectory.state(t).world_from_body});
  return poses;
}

double ateRmse(const Trajectory& truth, const Trajectory& estimate) {
  const ev::Alignment a = ev::alignTrajectory(truth, estimate, ev::AlignmentMode::SE3);
  return ev::absoluteError(truth, a.apply(estimate)).translation_m.rmse;
}

TEST(DriftedOdometry, IsDeterministicForASeedAndKeepsTimesAndTheFirstPose) {
  const Trajectory truth = garageScanPoses(30.0);
  ms::DriftedOdometryOptions o;
  o.seed = 7;
  const Trajectory a = ms::driftedTrajectory(truth, o), b = ms::driftedTrajectory(truth, o);
  ASSERT_EQ(a.size(), truth.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].t, truth[i].t);
    ASSERT_EQ(a[i].pose.matrix(), b[i].pose.matrix()) << i;  // bit for bit
  }
  EXPECT_EQ(a.front().pose.matrix(), truth.front().pose.matrix());
  EXPECT_GT((a.back().pose.translation() - truth.back().pose.translation()).norm(), 0.01);
  o.seed = 8;
  const Trajectory c = ms::driftedTrajectory(truth, o);
  EXPECT_GT((c.back().pose.translation() - a.back().pose.translation()).norm(), 1e-3);
}

TEST(DriftedOdometry, ScaleZeroIsTheTruthAndScaleScalesTheDrift) {
  const Trajectory truth = garageScanPoses(60.0);
  ms::DriftedOdometryOptions o;
  o.scale = 0.0;
  const Trajectory same = ms::driftedTrajectory(truth, o);
  for (std::size_t i = 0; i < truth.size(); ++i) EXPECT_TRUE(same[i].pose.isApprox(truth[i].pose, 1e-9)) << i;
  o.scale = 1.0;
  const double one = ateRmse(truth, ms::driftedTrajectory(truth, o));
  o.scale = 0.5;
  const double half = ateRmse(truth, ms::driftedTrajectory(truth, o));
  // Small errors compose almost linearly: half the sigmas, about half the ATE.
  EXPECT_NEAR(half / one, 0.5, 0.1);
  EXPECT_TRUE(ms::driftedTrajectory({}, o).empty());
}

TEST(DriftedOdometry, AboutOneMetreAteAfterThreeMinutesWithAccurateLocalMotion) {
  // The error grows with the drive (heading-rate bias) while every 10 m of it stays accurate.
  ev::RelativeErrorOptions ten_metres;
  ten_metres.delta = 10.0;
  ten_metres.pairs = ev::PairSelection::AllPairs;
  double previous = 0.0;
  for (const double duration : {60.0, 120.0, 180.0}) {
    const Trajectory truth = garageScanPoses(duration);
    double sum = 0.0, worst_t = 0.0, worst_r = 0.0, seed1 = 0.0;
    const int seeds = 10;
    for (int seed = 1; seed <= seeds; ++seed) {
      ms::DriftedOdometryOptions o;
      o.seed = static_cast<std::uint64_t>(seed);
      const Trajectory drifted = ms::driftedTrajectory(truth, o);
      const double ate = ateRmse(truth, drifted);
      EXPECT_LT(ate, 4.0) << duration << " s, seed " << seed;
      sum += ate;
      if (seed == 1) seed1 = ate;
      const ev::RelativeErrorResult rpe = ev::relativeError(truth, drifted, ten_metres);
      ASSERT_TRUE(rpe.available());
      worst_t = std::max(worst_t, rpe.translation_m.max);
      worst_r = std::max(worst_r, rpe.rotation_deg.max);
    }
    std::printf("  %.0f s garage drive: mean ATE %.2f m over %d seeds (seed 1: %.2f m); over 10 m at worst %.3f m "
                "(%.1f %%), %.2f deg\n",
                duration, sum / seeds, seeds, seed1, worst_t, 100.0 * worst_t / 10.0, worst_r);
    EXPECT_LE(worst_t, 0.2) << duration << " s: 2 % of 10 m";
    // The heading-rate bias gives ~0.9 deg over 10 m and ~0.7 m ATE after 180 m of laps: on a
    // drive that goes round the same laps, an SE(3) alignment takes up half of any steady
    // heading drift, so ~1 m of ATE would need more than 1 deg over 10 m.
    EXPECT_LE(worst_r, 1.2) << duration << " s";
    if (duration == 180.0) {
      EXPECT_GT(sum / seeds, 0.55);
      EXPECT_LT(sum / seeds, 1.2);
      EXPECT_GT(seed1, 0.45);  // the benchmark's drive (scripts/bench loops) has a clear drift to remove
    }
    EXPECT_GT(sum / seeds, previous) << "the drift grows with the distance";
    previous = sum / seeds;
  }
}

TEST(DriftedOdometry, ValidateRefusesBadSigmas) {
  ms::DriftedOdometryOptions o;
  EXPECT_EQ(o.validate(), "");
  o.scale = -1.0;
  EXPECT_NE(o.validate().find("scale"), std::string::npos);
  EXPECT_THROW(ms::driftedTrajectory({}, o), std::invalid_argument);
  o.scale = 1.0;
  o.heading_rate = std::nan("");
  EXPECT_NE(o.validate().find("heading"), std::string::npos);
}

}  // namespace
