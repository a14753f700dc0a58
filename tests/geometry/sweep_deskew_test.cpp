// Constant-velocity deskew of one sweep: points measured from the moving sensor come back to the
// sweep-end frame where the world says they are.
#include <gtest/gtest.h>

#include <cmath>

#include "mapstation/geometry/sweep_deskew.hpp"

namespace mapstation::geometry {
namespace {

struct Sweep {
  Pose3 begin = Pose3::Identity(), end = Pose3::Identity();
  std::vector<Eigen::Vector3d> world, measured;
  std::vector<float> fraction;
};

// The sensor drives 0.15 m forward and turns 3 degrees during the sweep (walking speed, 10 Hz).
Sweep makeSweep(const std::vector<double>& fractions) {
  Sweep s;
  s.begin.translation() = Eigen::Vector3d(1.0, 2.0, 0.5);
  s.end = s.begin * se3Exp((Vector6d() << 0.15, 0.0, 0.0, 0.0, 0.0, 3.0 * M_PI / 180.0).finished());
  const Vector6d xi = se3Log(relativePose(s.begin, s.end));
  for (std::size_t i = 0; i < fractions.size(); ++i) {
    const Eigen::Vector3d p(5.0 + 0.1 * static_cast<double>(i), -2.0 + 0.3 * static_cast<double>(i % 7), 1.0);
    const Pose3 at = s.begin * se3Exp(xi * fractions[i]);
    s.world.push_back(p);
    s.measured.push_back(at.inverse() * p);
    s.fraction.push_back(static_cast<float>(fractions[i]));
  }
  return s;
}

TEST(SweepDeskew, PointsAtTheSampleInstantsAreExact) {
  std::vector<double> fractions;
  for (int k = 0; k < 32; ++k) fractions.push_back((k + 0.5) / 32.0);
  const Sweep s = makeSweep(fractions);
  const auto deskewed = deskewToSweepEnd(s.measured, s.fraction, s.begin, s.end, 32);
  for (std::size_t i = 0; i < deskewed.size(); ++i) {
    EXPECT_LT((s.end * deskewed[i] - s.world[i]).norm(), 1e-6) << i;
  }
}

TEST(SweepDeskew, AnyInstantIsWithinTheSamplingBound) {
  std::vector<double> fractions;
  for (int k = 0; k <= 100; ++k) fractions.push_back(k / 100.0);
  const Sweep s = makeSweep(fractions);
  const auto deskewed = deskewToSweepEnd(s.measured, s.fraction, s.begin, s.end, 32);
  double worst_raw = 0.0;
  for (std::size_t i = 0; i < deskewed.size(); ++i) {
    // Half a sample of the motion: 0.15 m / 64 plus the turn's lever arm (range * 3 deg / 64).
    const double range = (s.world[i] - s.end.translation()).norm();
    EXPECT_LT((s.end * deskewed[i] - s.world[i]).norm(), 0.15 / 64 + range * (3.0 * M_PI / 180.0) / 64) << i;
    worst_raw = std::max(worst_raw, (s.end * s.measured[i] - s.world[i]).norm());
  }
  EXPECT_GT(worst_raw, 0.1);  // the distortion the deskew removed
}

TEST(SweepDeskew, PointsWithoutTimeStayAndSizesMustMatch) {
  Sweep s = makeSweep({0.0, 0.5});
  s.fraction[1] = NAN;
  const auto deskewed = deskewToSweepEnd(s.measured, s.fraction, s.begin, s.end);
  EXPECT_EQ(deskewed[1], s.measured[1]);
  EXPECT_THROW(deskewToSweepEnd(s.measured, {0.0f}, s.begin, s.end), std::invalid_argument);
  EXPECT_THROW(sweepPoseSamples(s.begin, s.end, 0), std::invalid_argument);
  EXPECT_EQ(sweepSampleIndex(1.0, 32), 31);
  EXPECT_EQ(sweepSampleIndex(-0.2, 32), 0);
}

}  // namespace
}  // namespace mapstation::geometry
