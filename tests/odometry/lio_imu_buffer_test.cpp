// The LiDAR-inertial odometry's IMU buffer stays bounded on a long stretch of failing scans: the
// samples behind the last scan end are dropped after failed scans as after registered ones.
#include <gtest/gtest.h>

#include <vector>

#include "mapstation/odometry/lidar_inertial_odometry.hpp"

namespace mapstation::odometry {
namespace {

constexpr double kImuRate = 200.0;

// A still IMU (no rotation, the specific force holding against gravity) at kImuRate from t = 0.
geometry::ImuSample stillSample(int k) {
  geometry::ImuSample s;
  s.t = k / kImuRate;
  s.acc = Eigen::Vector3d(0.0, 0.0, geometry::kStandardGravity);
  return s;
}

// A wall 5 m ahead: enough points to start the map.
std::vector<Eigen::Vector3d> wall() {
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < 20; ++i) {
    for (int j = 0; j < 20; ++j) points.emplace_back(5.0, -1.0 + 0.1 * i, -1.0 + 0.1 * j);
  }
  return points;
}

TEST(LidarInertialOdometry, ImuBufferIsPrunedAfterFailedScansToo) {
  LidarInertialOdometry lio;
  int next_sample = 0;
  const auto feedImuUpTo = [&](double t) {
    while (next_sample / kImuRate <= t + 0.05) lio.addImu(stillSample(next_sample++));
  };
  feedImuUpTo(1.5);
  ASSERT_EQ(lio.registerScan(wall(), {}, 1.5).status, ScanStatus::Ok);
  ASSERT_TRUE(lio.initialized());

  // 30 s of scans with three points each: every one fails and keeps the IMU prediction.
  const std::vector<Eigen::Vector3d> too_few{{5.0, 0.0, 0.0}, {5.0, 0.1, 0.0}, {5.0, 0.0, 0.1}};
  std::size_t largest_buffer = 0;
  int scans = 0;
  for (double t = 1.6; t < 31.5; t += 0.1, ++scans) {
    feedImuUpTo(t);
    const LioScanResult r = lio.registerScan(too_few, {}, t);
    ASSERT_EQ(r.status, ScanStatus::TooFewPoints) << "scan at " << t << " s: " << r.message;
    EXPECT_FALSE(r.imu_gap) << "scan at " << t << " s: " << r.warning;
    EXPECT_GE(r.imu_samples, 19) << "scan at " << t << " s";
    largest_buffer = std::max(largest_buffer, lio.bufferedImuSamples());
  }
  EXPECT_GT(scans, 290);
  EXPECT_GT(next_sample, 6000);
  // Pruned in batches: at most the 1000 + 1 samples before the cut, the second up to the scan end
  // and the few fed ahead of it.
  EXPECT_LT(largest_buffer, 1000u + 1u + 2u * static_cast<std::size_t>(kImuRate));
  // Still at rest: dead reckoning on a still IMU keeps the start (the prediction is usable).
  EXPECT_LT(lio.state().p.norm(), 1e-6);
  EXPECT_LT(lio.state().v.norm(), 1e-6);
}

}  // namespace
}  // namespace mapstation::odometry
