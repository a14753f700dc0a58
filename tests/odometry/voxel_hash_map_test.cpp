#include "mapstation/odometry/voxel_hash_map.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

namespace mapstation::odometry {
namespace {

std::vector<Eigen::Vector3d> randomPoints(std::size_t n, double extent, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-extent, extent);
  std::vector<Eigen::Vector3d> points;
  for (std::size_t i = 0; i < n; ++i) points.emplace_back(u(rng), u(rng), u(rng));
  return points;
}

TEST(VoxelHashMap, RefusesBadParameters) {
  EXPECT_THROW(VoxelHashMap(0.0, 10), std::invalid_argument);
  EXPECT_THROW(VoxelHashMap(-1.0, 10), std::invalid_argument);
  EXPECT_THROW(VoxelHashMap(0.5, 0), std::invalid_argument);
}

TEST(VoxelHashMap, NearestNeighboursMatchBruteForceWithinTheSearchRegion) {
  VoxelHashMap map(1.0, 1000);  // large capacity: every point is stored unless too close
  const auto points = randomPoints(3000, 5.0, 1);
  map.insert(points);
  const auto stored = map.points();
  ASSERT_EQ(stored.size(), map.pointCount());
  const auto queries = randomPoints(200, 5.0, 2);
  Eigen::Vector3d found[8];
  double squared[8];
  for (const auto& q : queries) {
    // Within one voxel edge every candidate lies in the 27 voxels around q: exact kNN.
    const double max_distance = 1.0;
    const int n = map.nearestNeighbours(q, 8, max_distance, found, squared);
    std::vector<double> brute;
    for (const auto& p : stored) {
      if ((p - q).norm() <= max_distance) brute.push_back((p - q).squaredNorm());
    }
    std::sort(brute.begin(), brute.end());
    ASSERT_EQ(n, static_cast<int>(std::min<std::size_t>(8, brute.size())));
    for (int i = 0; i < n; ++i) {
      EXPECT_NEAR(squared[i], brute[static_cast<std::size_t>(i)], 1e-12);
      EXPECT_NEAR((found[i] - q).squaredNorm(), squared[i], 1e-12);
    }
  }
}

TEST(VoxelHashMap, CapsPointsPerVoxelAndSpacesThem) {
  VoxelHashMap map(1.0, 4);
  // 100 points in one voxel: only 4 kept, all at least size / sqrt(4) = 0.5 apart.
  const auto points = randomPoints(100, 0.49, 3);
  std::vector<Eigen::Vector3d> shifted;
  for (const auto& p : points) shifted.push_back(p + Eigen::Vector3d::Constant(0.5));
  const std::size_t stored = map.insert(shifted);
  EXPECT_EQ(map.voxelCount(), 1u);
  EXPECT_LE(stored, 4u);
  EXPECT_GE(stored, 2u);
  const auto kept = map.points();
  for (std::size_t i = 0; i < kept.size(); ++i) {
    for (std::size_t j = i + 1; j < kept.size(); ++j) EXPECT_GE((kept[i] - kept[j]).norm(), 0.5);
  }
  // Inserting the same points again adds nothing.
  EXPECT_EQ(map.insert(shifted), 0u);
}

TEST(VoxelHashMap, IgnoresNonFinitePoints) {
  VoxelHashMap map(0.5, 10);
  const double nan = std::nan("");
  EXPECT_EQ(map.insert({Eigen::Vector3d(nan, 0, 0), Eigen::Vector3d(1, 1, 1)}), 1u);
  Eigen::Vector3d found[1];
  double squared[1];
  EXPECT_EQ(map.nearestNeighbours(Eigen::Vector3d(nan, 0, 0), 1, 1.0, found, squared), 0);
}

TEST(VoxelHashMap, RemovesFarVoxelsAndKeepsSearchingCorrectly) {
  VoxelHashMap map(0.5, 20);
  std::vector<Eigen::Vector3d> line;
  for (int i = 0; i < 400; ++i) line.emplace_back(0.1 * i + 0.05, 0.2, 0.3);  // x in [0, 40]
  map.insert(line);
  const std::size_t before = map.voxelCount();
  EXPECT_EQ(before, 80u);
  const std::size_t removed = map.removeFarFrom(Eigen::Vector3d(35.0, 0.2, 0.3), 10.0);
  EXPECT_GT(removed, 0u);
  EXPECT_EQ(map.voxelCount(), before - removed);
  for (const auto& p : map.points()) EXPECT_LE((p - Eigen::Vector3d(35.0, 0.2, 0.3)).norm(), 10.0 + 0.5 * std::sqrt(3.0));
  // The index was rebuilt: the survivors are still found, the removed ones are not.
  Eigen::Vector3d found[1];
  double squared[1];
  EXPECT_EQ(map.nearestNeighbours(Eigen::Vector3d(30.05, 0.2, 0.3), 1, 0.2, found, squared), 1);
  EXPECT_NEAR(found[0].x(), 30.05, 1e-9);
  EXPECT_EQ(map.nearestNeighbours(Eigen::Vector3d(5.05, 0.2, 0.3), 1, 0.2, found, squared), 0);
  // Points added after the removal land in new voxels.
  map.insert({Eigen::Vector3d(5.05, 0.2, 0.3)});
  EXPECT_EQ(map.nearestNeighbours(Eigen::Vector3d(5.05, 0.2, 0.3), 1, 0.2, found, squared), 1);
  map.clear();
  EXPECT_TRUE(map.empty());
  EXPECT_EQ(map.pointCount(), 0u);
}

TEST(VoxelHashMap, HandlesNegativeCoordinatesAcrossVoxelBorders) {
  VoxelHashMap map(1.0, 10);
  map.insert({Eigen::Vector3d(-0.05, -0.05, -0.05)});
  Eigen::Vector3d found[1];
  double squared[1];
  // The query sits in voxel (0,0,0); the point in (-1,-1,-1), a diagonal neighbour.
  ASSERT_EQ(map.nearestNeighbours(Eigen::Vector3d(0.05, 0.05, 0.05), 1, 0.5, found, squared), 1);
  EXPECT_NEAR(squared[0], 3 * 0.01, 1e-12);
}

}  // namespace
}  // namespace mapstation::odometry
