// Bad or empty input must give a clear failure status, never a pose that looks measured.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "mapstation/odometry/lidar_odometry.hpp"
#include "synthetic_lidar_world.hpp"

namespace mapstation::odometry {
namespace {

using geometry::Pose3;

std::vector<Eigen::Vector3d> roomScanAt(double t) {
  test::SpinningLidar lidar;
  lidar.rings = 16;
  lidar.columns = 360;
  std::mt19937 rng(1);
  return test::simulateScan(test::pillarRoom(), lidar, test::roomWalkPose, t, false, rng).points;
}

LidarOdometryOptions options() {
  LidarOdometryOptions o = LidarOdometryOptions::indoorWalking();
  o.threads = 1;
  return o;
}

TEST(DegenerateScans, EmptyFirstScanFailsWithoutTouchingTheMap) {
  LidarOdometry odometry(options());
  const ScanResult r = odometry.registerScan({}, {}, 0.0);
  EXPECT_EQ(r.status, ScanStatus::TooFewPoints);
  EXPECT_FALSE(r.ok());
  EXPECT_NE(r.message.find("0 usable points"), std::string::npos) << r.message;
  EXPECT_TRUE(r.pose.isApprox(Pose3::Identity()));
  EXPECT_TRUE(odometry.map().empty());
  EXPECT_TRUE(odometry.trajectory().empty());
}

TEST(DegenerateScans, NinePointsAreTooFew) {
  LidarOdometry odometry(options());
  std::vector<Eigen::Vector3d> nine;
  for (int i = 0; i < 9; ++i) nine.emplace_back(2.0 + i, 1.0, 0.5);
  const ScanResult r = odometry.registerScan(nine, {}, 0.0);
  EXPECT_EQ(r.status, ScanStatus::TooFewPoints);
  EXPECT_EQ(r.used_points, 9u);
}

TEST(DegenerateScans, PointsInOneVoxelAreTooFewAfterThinning) {
  LidarOdometry odometry(options());
  const std::vector<Eigen::Vector3d> clump(50, Eigen::Vector3d(3.0, 0.0, 0.0));
  const ScanResult r = odometry.registerScan(clump, {}, 0.0);
  EXPECT_EQ(r.status, ScanStatus::TooFewPoints);
  EXPECT_EQ(r.source_points, 1u);
}

TEST(DegenerateScans, NonFinitePointsAreDroppedAndCounted) {
  LidarOdometry odometry(options());
  std::vector<Eigen::Vector3d> points = roomScanAt(1.0);
  const std::size_t good = points.size();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  points.emplace_back(nan, 1.0, 1.0);
  points.emplace_back(1.0, std::numeric_limits<double>::infinity(), 1.0);
  const ScanResult r = odometry.registerScan(points, {}, 1.0);
  ASSERT_TRUE(r.ok()) << r.summary();
  EXPECT_EQ(r.dropped_points, 2u);
  EXPECT_LE(r.used_points, good);

  const std::vector<Eigen::Vector3d> all_nan(100, Eigen::Vector3d(nan, nan, nan));
  const ScanResult bad = odometry.registerScan(all_nan, {}, 2.0);
  EXPECT_EQ(bad.status, ScanStatus::TooFewPoints);
  EXPECT_EQ(bad.dropped_points, 100u);
}

TEST(DegenerateScans, InvalidTimesAreRefused) {
  LidarOdometry odometry(options());
  const auto points = roomScanAt(1.0);
  const ScanResult wrong_length = odometry.registerScan(points, {0.0, 0.1}, 1.0);
  EXPECT_EQ(wrong_length.status, ScanStatus::InvalidInput);
  EXPECT_NE(wrong_length.message.find("per-point times"), std::string::npos);
  const ScanResult nan_time = odometry.registerScan(points, {}, std::numeric_limits<double>::quiet_NaN());
  EXPECT_EQ(nan_time.status, ScanStatus::InvalidInput);

  ASSERT_TRUE(odometry.registerScan(points, {}, 1.0).ok());
  const ScanResult same_time = odometry.registerScan(points, {}, 1.0);
  EXPECT_EQ(same_time.status, ScanStatus::InvalidInput);
  EXPECT_EQ(odometry.trajectory().size(), 1u);  // refused scans do not advance the trajectory
}

TEST(DegenerateScans, TinyScanAfterAMapKeepsThePredictionAndTheMap) {
  LidarOdometry odometry(options(), test::roomWalkPose(1.0));
  ASSERT_TRUE(odometry.registerScan(roomScanAt(1.0), {}, 1.0).ok());
  ASSERT_TRUE(odometry.registerScan(roomScanAt(1.1), {}, 1.1).ok());
  const std::size_t voxels = odometry.map().voxelCount();
  const Pose3 prediction = odometry.trajectory().back().pose * geometry::se3Exp(0.1 * odometry.velocity());

  const std::vector<Eigen::Vector3d> few(5, Eigen::Vector3d(1.0, 2.0, 0.3));
  const ScanResult r = odometry.registerScan(few, {}, 1.2);
  EXPECT_EQ(r.status, ScanStatus::TooFewPoints);
  EXPECT_NE(r.message.find("prediction"), std::string::npos);
  EXPECT_TRUE(r.pose.isApprox(prediction, 1e-9));
  EXPECT_TRUE(r.information.isZero());
  EXPECT_EQ(odometry.map().voxelCount(), voxels);
  EXPECT_EQ(odometry.trajectory().size(), 3u);  // dead reckoning keeps the velocity model going
  // The next real scan still registers.
  const ScanResult next = odometry.registerScan(roomScanAt(1.3), {}, 1.3);
  EXPECT_TRUE(next.ok()) << next.summary();
}

TEST(DegenerateScans, AScanOfSomewhereElseFindsNoCorrespondences) {
  LidarOdometry odometry(options());
  ASSERT_TRUE(odometry.registerScan(roomScanAt(1.0), {}, 1.0).ok());
  // A dense sphere of points 25 m away, far outside every correspondence threshold.
  std::vector<Eigen::Vector3d> elsewhere;
  for (int i = 0; i < 400; ++i) {
    const double a = 0.1 * i, b = 0.37 * i;
    elsewhere.emplace_back(25.0 + 2.0 * std::cos(a) * std::cos(b), 2.0 * std::sin(a) * std::cos(b), 2.0 * std::sin(b));
  }
  const ScanResult r = odometry.registerScan(elsewhere, {}, 2.0);
  EXPECT_EQ(r.status, ScanStatus::TooFewCorrespondences);
  EXPECT_FALSE(r.ok());
  EXPECT_LT(r.correspondences, kMinScanPoints);
}

}  // namespace
}  // namespace mapstation::odometry
