// End-to-end odometry on synthetic scans with a known trajectory: a walk through a pillar room,
// once with static scans and once with motion distortion, plus a long corridor for the map bound.
#include "mapstation/odometry/lidar_odometry.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>

#include "synthetic_lidar_world.hpp"

namespace mapstation::odometry {
namespace {

using geometry::Pose3;
using test::poseError;

struct WalkErrors {
  double max_step_translation = 0.0, max_step_rotation_deg = 0.0;  // consecutive-scan motion errors
  double max_translation = 0.0, max_rotation_deg = 0.0;            // absolute, per scan
  double ate_rmse = 0.0;
  int failures = 0;
};

// Runs the odometry over `scans` consecutive sweeps of the room walk (starting at t = 0).
WalkErrors runRoomWalk(const LidarOdometryOptions& options, bool distorted, bool pass_times, int scans) {
  const test::BoxWorld world = test::pillarRoom();
  test::SpinningLidar lidar;
  lidar.range_noise = 0.005;
  std::mt19937 rng(7);
  std::vector<test::SimulatedScan> sweeps;
  for (int k = 0; k < scans; ++k) {
    sweeps.push_back(test::simulateScan(world, lidar, test::roomWalkPose, k * lidar.period, distorted, rng));
  }
  LidarOdometry odometry(options, sweeps.front().end_pose);
  WalkErrors errors;
  double sum_squared = 0.0;
  for (int k = 0; k < scans; ++k) {
    const auto& sweep = sweeps[static_cast<std::size_t>(k)];
    const ScanResult result =
        odometry.registerScan(sweep.points, pass_times ? sweep.times : std::vector<double>{}, sweep.end_time);
    if (!result.ok()) {
      ++errors.failures;
      ADD_FAILURE() << "scan " << k << ": " << result.summary();
      continue;
    }
    const auto absolute = poseError(result.pose, sweep.end_pose);
    errors.max_translation = std::max(errors.max_translation, absolute.translation);
    errors.max_rotation_deg = std::max(errors.max_rotation_deg, absolute.rotation_deg);
    sum_squared += absolute.translation * absolute.translation;
    if (k > 0) {
      const auto& before = sweeps[static_cast<std::size_t>(k - 1)];
      const auto& trajectory = odometry.trajectory();
      const Pose3 estimated_step = geometry::relativePose(trajectory[trajectory.size() - 2].pose, result.pose);
      const auto step = poseError(estimated_step, geometry::relativePose(before.end_pose, sweep.end_pose));
      errors.max_step_translation = std::max(errors.max_step_translation, step.translation);
      errors.max_step_rotation_deg = std::max(errors.max_step_rotation_deg, step.rotation_deg);
    }
  }
  errors.ate_rmse = std::sqrt(sum_squared / scans);
  return errors;
}

LidarOdometryOptions testOptions() {
  LidarOdometryOptions o = LidarOdometryOptions::indoorWalking();
  o.threads = 1;
  return o;
}

TEST(LidarOdometry, FollowsARoomWalkFromStaticScans) {
  const WalkErrors e = runRoomWalk(testOptions(), /*distorted=*/false, /*pass_times=*/false, 40);
  EXPECT_EQ(e.failures, 0);
  EXPECT_LT(e.max_step_translation, 0.01);
  EXPECT_LT(e.max_step_rotation_deg, 0.1);
  // Per scan the errors are below 1 cm / 0.1 degree; over the walk they add up a little.
  EXPECT_LT(e.max_translation, 0.02);
  EXPECT_LT(e.max_rotation_deg, 0.6);
  EXPECT_LT(e.ate_rmse, 0.01);
  std::printf("static: step %.4f m %.4f deg, max %.4f m %.4f deg, ATE %.4f m\n", e.max_step_translation,
              e.max_step_rotation_deg, e.max_translation, e.max_rotation_deg, e.ate_rmse);
}

TEST(LidarOdometry, DeskewRecoversADistortedRoomWalk) {
  const WalkErrors e = runRoomWalk(testOptions(), /*distorted=*/true, /*pass_times=*/true, 40);
  EXPECT_EQ(e.failures, 0);
  EXPECT_LT(e.max_step_translation, 0.01);
  EXPECT_LT(e.max_step_rotation_deg, 0.1);
  // Per scan the errors are below 1 cm / 0.1 degree; over the walk they add up a little.
  EXPECT_LT(e.max_translation, 0.02);
  EXPECT_LT(e.max_rotation_deg, 0.6);
  EXPECT_LT(e.ate_rmse, 0.01);
  std::printf("deskewed: step %.4f m %.4f deg, max %.4f m %.4f deg, ATE %.4f m\n", e.max_step_translation,
              e.max_step_rotation_deg, e.max_translation, e.max_rotation_deg, e.ate_rmse);
}

TEST(LidarOdometry, WithoutDeskewTheDistortedWalkIsClearlyWorse) {
  LidarOdometryOptions o = testOptions();
  o.deskew = false;
  const WalkErrors raw = runRoomWalk(o, /*distorted=*/true, /*pass_times=*/true, 25);
  const WalkErrors fixed = runRoomWalk(testOptions(), /*distorted=*/true, /*pass_times=*/true, 25);
  // The sweep moves ~9 cm and turns up to ~3 degrees: uncorrected, that shows up in the poses.
  EXPECT_GT(raw.max_translation, 3.0 * fixed.max_translation);
  std::printf("not deskewed: max %.4f m %.4f deg (deskewed %.4f m)\n", raw.max_translation, raw.max_rotation_deg,
              fixed.max_translation);
}

TEST(LidarOdometry, SerialAndThreadedRunsAgree) {
  LidarOdometryOptions threaded = testOptions();
  threaded.threads = 2;
  const WalkErrors serial = runRoomWalk(testOptions(), false, false, 15);
  const WalkErrors parallel = runRoomWalk(threaded, false, false, 15);
  EXPECT_EQ(parallel.failures, 0);
  // Only the summation order differs.
  EXPECT_NEAR(serial.ate_rmse, parallel.ate_rmse, 1e-4);
}

TEST(LidarOdometry, ResultCarriesInformationAndDeskewedPoints) {
  const test::BoxWorld world = test::pillarRoom();
  test::SpinningLidar lidar;
  std::mt19937 rng(3);
  std::vector<test::SimulatedScan> sweeps;
  for (int k = 0; k < 12; ++k) sweeps.push_back(test::simulateScan(world, lidar, test::roomWalkPose, k * lidar.period, true, rng));
  LidarOdometry odometry(testOptions(), sweeps.front().end_pose);
  const ScanResult r0 = odometry.registerScan(sweeps[0].points, sweeps[0].times, sweeps[0].end_time);
  ASSERT_TRUE(r0.ok()) << r0.summary();
  EXPECT_TRUE(r0.first_scan);
  EXPECT_FALSE(r0.deskewed);  // no velocity yet
  EXPECT_EQ(r0.correspondences, 0u);
  EXPECT_TRUE(r0.information.isZero());
  EXPECT_GT(odometry.map().voxelCount(), 100u);
  // The shared vocabulary: the first scan defines the map, which counts as converged.
  EXPECT_EQ(r0.run().status, mapstation::common::RunStatus::Converged);
  EXPECT_EQ(r0.run().seconds, r0.milliseconds / 1000.0);

  ScanResult r;
  for (std::size_t k = 1; k < sweeps.size(); ++k) {
    r = odometry.registerScan(sweeps[k].points, sweeps[k].times, sweeps[k].end_time);
    ASSERT_TRUE(r.ok()) << "scan " << k << ": " << r.summary();
    EXPECT_TRUE(r.run().usable());
    EXPECT_EQ(r.run().converged(), r.converged);
    EXPECT_EQ(r.run().iterations_used, r.iterations);
  }
  const test::SimulatedScan& last = sweeps.back();
  EXPECT_TRUE(r.deskewed);
  EXPECT_TRUE(r.converged);
  EXPECT_GT(r.correspondences, r.source_points / 2);
  EXPECT_GT(r.fitness, 0.5);
  EXPECT_GT(r.plane_correspondences, r.correspondences / 2);  // walls, floor, ceiling
  // Information: symmetric positive definite (a room constrains all six degrees of freedom).
  EXPECT_TRUE(r.information.isApprox(r.information.transpose(), 1e-9));
  const Eigen::SelfAdjointEigenSolver<geometry::Matrix6d> eigen(r.information);
  EXPECT_GT(eigen.eigenvalues().minCoeff(), 0.0);
  // Deskewed points: one per input point; the first column (0.1 s before the end) has moved.
  ASSERT_EQ(r.deskewed_points.size(), last.points.size());
  EXPECT_GT((r.deskewed_points.front() - last.points.front()).norm(), 0.02);
  EXPECT_LT((r.deskewed_points.back() - last.points.back()).norm(), 1e-3);  // the end of the sweep
  // Deskewed and placed with the estimated pose, the first point lies where the world has it.
  const Eigen::Vector3d world_point = test::roomWalkPose(last.end_time - last.times.back()) * last.points.front();
  EXPECT_LT((r.pose * r.deskewed_points.front() - world_point).norm(), 0.02);
  EXPECT_FALSE(r.summary().empty());
}

TEST(LidarOdometry, MapStaysBoundedOnALongStraightPath) {
  const test::BoxWorld corridor = test::pillarCorridor(140.0, 11);
  test::SpinningLidar lidar;
  lidar.rings = 16;
  lidar.columns = 360;
  lidar.max_range = 30.0;
  lidar.range_noise = 0.005;
  LidarOdometryOptions o = testOptions();
  o.map_radius = 20.0;
  o.voxel_size = 0.3;
  // Starts at rest and accelerates to 1.5 m/s over 3 s; scans every 0.5 s (0.75 m apart).
  const double speed = 1.5, ramp = 3.0, step_time = 0.5;
  auto pose_at = [&](double t) {
    const double s = t < ramp ? t / 2.0 - ramp / (2.0 * M_PI) * std::sin(M_PI * t / ramp) : t - ramp / 2.0;
    return geometry::makePose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(speed * s, 0.3, 1.2));
  };
  std::mt19937 rng(5);
  LidarOdometry odometry(o, pose_at(lidar.period * (lidar.columns - 1) / lidar.columns));
  std::vector<std::size_t> voxels;
  double max_error = 0.0, max_point_distance = 0.0;
  const int scans = 130;  // ~95 m, almost five map radii
  for (int k = 0; k < scans; ++k) {
    const auto sweep = test::simulateScan(corridor, lidar, pose_at, k * step_time, false, rng);
    const ScanResult result = odometry.registerScan(sweep.points, {}, sweep.end_time);
    ASSERT_TRUE(result.ok()) << "scan " << k << ": " << result.summary();
    max_error = std::max(max_error, poseError(result.pose, sweep.end_pose).translation);
    voxels.push_back(odometry.map().voxelCount());
    if (k == scans - 1) {
      for (const auto& p : odometry.map().points()) {
        max_point_distance = std::max(max_point_distance, (p - result.pose.translation()).norm());
      }
    }
  }
  EXPECT_LT(max_error, 0.15);  // drift over ~95 m of corridor
  // Once the robot is two radii in (40 m, scan 54) the count is flat: no growth to the end.
  const std::size_t settled = voxels[60];
  const std::size_t late_max = *std::max_element(voxels.begin() + 60, voxels.end());
  EXPECT_LT(static_cast<double>(late_max), 1.15 * settled);
  EXPECT_GT(static_cast<double>(voxels.back()), 0.85 * settled);
  // Nothing survives beyond the radius (plus the voxel whose first point decided).
  EXPECT_LT(max_point_distance, o.map_radius + std::sqrt(3.0) * o.map_voxel_size);
  std::printf("map voxels: scan 20 %zu, scan 60 %zu, max after %zu, last %zu\n", voxels[20], settled, late_max,
              voxels.back());
}

}  // namespace
}  // namespace mapstation::odometry
