#include "mapstation/geometry/voxel_downsample.hpp"
#include "mapstation/odometry/scan_preprocessing.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "mapstation/odometry/adaptive_threshold.hpp"

namespace mapstation::odometry {
namespace {

TEST(ScanPreprocessing, SelectInRangeDropsNonFiniteAndOutOfRange) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<Eigen::Vector3d> points = {
      {0.1, 0, 0}, {1, 0, 0}, {0, 5, 0}, {30, 0, 0}, {nan, 0, 0}, {0, 0, 2}};
  EXPECT_EQ(selectInRange(points, {}, 0.5, 10.0), (std::vector<std::size_t>{1, 2, 5}));
  const std::vector<double> times = {0.0, 0.01, nan, 0.02, 0.03, 0.04};
  EXPECT_EQ(selectInRange(points, times, 0.5, 10.0), (std::vector<std::size_t>{1, 5}));
}

TEST(ScanPreprocessing, VoxelDownsampleKeepsOnePointPerVoxel) {
  const std::vector<Eigen::Vector3d> points = {
      {0.1, 0.1, 0.1}, {0.2, 0.2, 0.2}, {1.1, 0.1, 0.1}, {-0.1, 0.1, 0.1}, {1.9, 0.9, 0.9}};
  const std::vector<std::size_t> all = {0, 1, 2, 3, 4};
  // Voxels of 1 m: {0,1} share one, 2 and 4 share one, 3 is on the other side of x = 0.
  EXPECT_EQ(geometry::voxelFirstPoints(points, all, 1.0), (std::vector<std::size_t>{0, 2, 3}));
  EXPECT_EQ(geometry::voxelFirstPoints(points, {1, 4}, 1.0), (std::vector<std::size_t>{1, 4}));
}

TEST(ScanPreprocessing, DeskewMatchesTheConstantVelocityModel) {
  geometry::Vector6d v;
  v << 1.0, 0.2, 0.0, 0.05, -0.02, 0.6;  // 1 m/s forward, turning at 0.6 rad/s
  std::vector<Eigen::Vector3d> points;
  std::vector<double> times;
  for (int i = 0; i <= 100; ++i) {
    points.emplace_back(5.0 + 0.01 * i, -3.0, 1.0);
    times.push_back(0.001 * i);  // sweep of 0.1 s, the last point defines the scan end
  }
  const auto out = deskewPoints(points, times, v);
  ASSERT_EQ(out.size(), points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3d exact = geometry::se3Exp((times[i] - 0.1) * v) * points[i];
    EXPECT_LT((out[i] - exact).norm(), 1e-3);  // the tabulated exponential is within a millimetre
  }
  EXPECT_LT((out.back() - points.back()).norm(), 1e-12);  // the end is the reference frame
  EXPECT_GT((out.front() - points.front()).norm(), 0.1);  // 0.1 s of motion at the start
  const std::vector<std::size_t> some = {0, 50};
  const auto subset = deskewPoints(points, times, v, &some);
  ASSERT_EQ(subset.size(), 2u);
  EXPECT_LT((subset[1] - out[50]).norm(), 1e-12);
}

TEST(AdaptiveThreshold, StartsAtTheInitialValueAndLearnsFromMovingScans) {
  AdaptiveThresholdOptions o;
  o.initial_threshold = 2.0;
  o.min_motion = 0.1;
  o.min_threshold = 0.3;
  o.max_threshold = 3.0;
  o.max_range = 50.0;
  AdaptiveThreshold threshold(o);
  EXPECT_DOUBLE_EQ(threshold.correspondenceDistance(), 2.0);
  EXPECT_DOUBLE_EQ(threshold.kernelScale(), 2.0 / 9.0);

  const geometry::Pose3 still = geometry::Pose3::Identity();
  geometry::Pose3 off = geometry::Pose3::Identity();
  off.translation() = Eigen::Vector3d(0.2, 0.0, 0.0);
  threshold.update(off, still);  // the robot did not move: no sample
  EXPECT_EQ(threshold.samples(), 0);

  const geometry::Pose3 moved = geometry::makePose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(1.0, 0, 0));
  threshold.update(off, moved);
  EXPECT_EQ(threshold.samples(), 1);
  EXPECT_NEAR(threshold.correspondenceDistance(), 0.6, 1e-12);  // 3 x 0.2 m

  // A rotation error counts as the chord it sweeps at max range.
  const geometry::Pose3 turned = geometry::poseFromRodrigues(Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, 0.01));
  EXPECT_NEAR(threshold.displacementAtRange(turned), 2.0 * 50.0 * std::sin(0.005), 1e-12);

  // A perfect model never drives the threshold below its floor.
  for (int i = 0; i < 100; ++i) threshold.update(still, moved);
  EXPECT_DOUBLE_EQ(threshold.correspondenceDistance(), 0.3);
  // Nor does a terrible one lift it above the search reach.
  const geometry::Pose3 way_off = geometry::poseFromRodrigues(Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, 0.5));
  for (int i = 0; i < 100; ++i) threshold.update(way_off, moved);
  EXPECT_DOUBLE_EQ(threshold.correspondenceDistance(), 3.0);
}

}  // namespace
}  // namespace mapstation::odometry
