// Buckets of multiview NDT: covariance regularization, which buckets are kept (points, scans),
// and that cutting space into partitions changes nothing but the bookkeeping.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>

#include "mapstation/refine/bucket_grid.hpp"
#include "synthetic_scans.hpp"

namespace mr = mapstation::refine;

TEST(BucketGrid, RegularizationBoundsTheWeightOfAFlatBucket) {
  Eigen::Matrix3d flat = Eigen::Vector3d(0.01, 0.005, 0.0).asDiagonal();
  Eigen::Matrix3d info;
  ASSERT_TRUE(mr::regularizedInformation(flat, 0.01, 1e-6, info));
  const Eigen::Vector3d w = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(info).eigenvalues();
  EXPECT_NEAR(w[2], 1.0 / (0.01 * 0.01), 1e-6);  // the normal: floor = ratio * largest
  EXPECT_NEAR(w[0], 1.0 / 0.01, 1e-9);
  // The absolute floor wins for a bucket that is tiny in every direction.
  ASSERT_TRUE(mr::regularizedInformation(Eigen::Matrix3d::Identity() * 1e-9, 0.01, 1e-6, info));
  EXPECT_NEAR(info(0, 0), 1e6, 1e-3);
  EXPECT_FALSE(mr::regularizedInformation(Eigen::Matrix3d::Zero(), 0.01, 1e-6, info));
  Eigen::Matrix3d bad = Eigen::Matrix3d::Identity();
  bad(1, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(mr::regularizedInformation(bad, 0.01, 1e-6, info));
}

TEST(BucketGrid, KeepsBucketsWithEnoughPointsFromTwoScans) {
  // Scan 0: 10 points in bucket A, 3 in bucket B; scan 1: 10 in A, 10 in C (alone).
  std::vector<std::vector<Eigen::Vector3d>> world(2);
  for (int i = 0; i < 10; ++i) {
    world[0].emplace_back(0.05 + 0.02 * i, 0.1 + 0.01 * (i % 3), 0.1 + 0.015 * (i % 4));
    world[1].emplace_back(0.06 + 0.02 * i, 0.12 + 0.01 * (i % 2), 0.1 + 0.01 * (i % 5));
    world[1].emplace_back(1.85 + 0.015 * i, 0.1 + 0.01 * (i % 3), 0.1 + 0.015 * (i % 4));
  }
  for (int i = 0; i < 3; ++i) world[0].emplace_back(1.05 + 0.05 * i, 0.1, 0.1 + 0.01 * i);
  mr::RefineOptions o;
  const mr::BucketGrid grid = mr::buildBucketGrid(world, o);
  EXPECT_EQ(grid.occupied_buckets, 3u);
  ASSERT_EQ(grid.gaussians.size(), 1u);
  EXPECT_EQ(grid.gaussians[0].points, 20u);
  EXPECT_EQ(grid.gaussians[0].scans, 2u);
  EXPECT_EQ(grid.assigned_points, 20u);
  EXPECT_EQ(grid.assignment[0][12], -1);  // bucket B: too few points
  EXPECT_EQ(grid.assignment[1][1], -1);   // bucket C: one scan only
  // With one scan allowed, bucket C becomes a Gaussian too.
  o.min_scans_per_bucket = 1;
  EXPECT_EQ(mr::buildBucketGrid(world, o).gaussians.size(), 2u);
}

TEST(BucketGrid, PartitionSizeChangesNothingButTheBookkeeping) {
  const auto room = mapstation::test::roomScans(4, 20000, 0.01, 3);
  std::vector<std::vector<Eigen::Vector3d>> world(room.scans.size());
  for (std::size_t s = 0; s < world.size(); ++s) {
    for (const auto& p : room.scans[s]) world[s].push_back(room.truth[s] * p);
  }
  auto means = [&](double partition) {
    mr::RefineOptions o;
    o.partition_size = partition;
    const mr::BucketGrid grid = mr::buildBucketGrid(world, o);
    std::vector<std::array<double, 4>> m;
    for (const auto& g : grid.gaussians) m.push_back({g.mean.x(), g.mean.y(), g.mean.z(), g.information.trace()});
    std::sort(m.begin(), m.end());
    return std::make_pair(m, grid.partitions);
  };
  const auto [one, parts_one] = means(30.0);
  const auto [many, parts_many] = means(1.5);
  EXPECT_LT(parts_one, parts_many);
  EXPECT_GT(parts_many, 20u);
  ASSERT_EQ(one.size(), many.size());
  ASSERT_GT(one.size(), 500u);
  for (std::size_t i = 0; i < one.size(); ++i) {
    for (int k = 0; k < 4; ++k) EXPECT_NEAR(one[i][k], many[i][k], 1e-9 * std::max(1.0, std::abs(one[i][k])));
  }
}

// The scan-frame version (what the refinement uses, no world copy) is the world-frame one.
TEST(BucketGrid, ScansMovedByTheirPosesGiveTheWorldFrameGrid) {
  const auto room = mapstation::test::roomScans(4, 5000, 0.01, 5);
  std::vector<std::vector<Eigen::Vector3d>> world(room.scans.size());
  for (std::size_t s = 0; s < world.size(); ++s) {
    for (const auto& p : room.scans[s]) world[s].push_back(room.truth[s] * p);
  }
  const mr::RefineOptions o;
  const mr::BucketGrid expected = mr::buildBucketGrid(world, o);
  const mr::BucketGrid moved = mr::buildBucketGrid(room.scans, room.truth, o);
  ASSERT_GT(expected.gaussians.size(), 100u);
  ASSERT_EQ(moved.gaussians.size(), expected.gaussians.size());
  for (std::size_t g = 0; g < expected.gaussians.size(); ++g) {
    ASSERT_EQ(moved.gaussians[g].mean, expected.gaussians[g].mean) << g;
    ASSERT_EQ(moved.gaussians[g].information, expected.gaussians[g].information) << g;
  }
  EXPECT_EQ(moved.assignment, expected.assignment);
  EXPECT_EQ(moved.partitions, expected.partitions);
  EXPECT_THROW(mr::buildBucketGrid(room.scans, {}, o), std::invalid_argument);
}
