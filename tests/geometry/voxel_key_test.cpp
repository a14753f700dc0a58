// The shared voxel key and index: floor per axis, the range check registration relies on, slots
// in insertion order through growth and rebuild, and the odometry's first-point thinning and the
// keyed centroids of the shared downsampler.
#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <random>

#include "mapstation/geometry/voxel_downsample.hpp"
#include "mapstation/geometry/voxel_key.hpp"

namespace mapstation::geometry {
namespace {

TEST(VoxelKey, FloorsEachAxis) {
  EXPECT_EQ(voxelKeyOf({0.05, -0.05, 1.99}, 10.0), (VoxelKey{0, -1, 19}));
  EXPECT_EQ(voxelKeyOf({-1e-12, 0.0, 2.0}, 1.0), (VoxelKey{-1, 0, 2}));
  EXPECT_EQ((VoxelKey{1, 2, 3}).offset(-1, 0, 1), (VoxelKey{0, 2, 4}));
}

TEST(VoxelKey, WithinDropsNonFiniteAndFarPoints) {
  constexpr std::int64_t limit = std::int64_t{1} << 20;
  EXPECT_EQ(voxelKeyWithin({0.5, -0.5, 3.2}, 1.0, limit), (VoxelKey{0, -1, 3}));
  EXPECT_EQ(voxelKeyWithin({-1048576.0, 1048575.9, 0.0}, 1.0, limit), (VoxelKey{-1048576, 1048575, 0}));
  EXPECT_FALSE(voxelKeyWithin({1048576.0, 0.0, 0.0}, 1.0, limit));
  EXPECT_FALSE(voxelKeyWithin({-1048576.5, 0.0, 0.0}, 1.0, limit));
  EXPECT_FALSE(voxelKeyWithin({std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0}, 1.0, limit));
  EXPECT_FALSE(voxelKeyWithin({0.0, std::numeric_limits<double>::infinity(), 0.0}, 1.0, limit));
  EXPECT_FALSE(voxelKeyWithin({0.0, 0.0, 1e300}, 1.0, limit));
}

TEST(VoxelIndex, SlotsFollowInsertionOrderThroughGrowthAndRebuild) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> coordinate(-50, 50);
  VoxelIndex index;
  std::vector<VoxelKey> inserted;
  for (int i = 0; i < 5000; ++i) {
    const VoxelKey k{coordinate(rng), coordinate(rng), coordinate(rng)};
    bool added = false;
    const std::int32_t slot = index.findOrAdd(k, added);
    const auto known = std::find(inserted.begin(), inserted.end(), k);
    EXPECT_EQ(added, known == inserted.end());
    if (added) inserted.push_back(k);
    EXPECT_EQ(slot, static_cast<std::int32_t>(std::find(inserted.begin(), inserted.end(), k) - inserted.begin()));
  }
  ASSERT_EQ(index.size(), inserted.size());
  for (std::size_t s = 0; s < inserted.size(); ++s) {
    EXPECT_EQ(index.key(s), inserted[s]);
    EXPECT_EQ(index.find(inserted[s]), static_cast<std::int32_t>(s));
  }
  EXPECT_EQ(index.find({1000, 0, 0}), VoxelIndex::kAbsent);

  std::vector<VoxelKey> kept(inserted.begin() + 10, inserted.begin() + 20);
  index.rebuild(kept);
  EXPECT_EQ(index.size(), 10u);
  EXPECT_EQ(index.find(kept[3]), 3);
  EXPECT_EQ(index.find(inserted[0]), VoxelIndex::kAbsent);
  index.clear();
  EXPECT_EQ(index.size(), 0u);
  EXPECT_EQ(index.find(kept[3]), VoxelIndex::kAbsent);
  EXPECT_EQ(VoxelIndex().find({0, 0, 0}), VoxelIndex::kAbsent);
}

TEST(VoxelFirstPoints, KeepsTheFirstCandidateOfEachVoxel) {
  const std::vector<Eigen::Vector3d> points = {{0.1, 0.1, 0.1}, {0.9, 0.2, 0.3}, {1.5, 0.0, 0.0}, {-0.5, 0.0, 0.0},
                                               {1.7, 0.1, 0.2}};
  EXPECT_EQ(voxelFirstPoints(points, {0, 1, 2, 3, 4}, 1.0), (std::vector<std::size_t>{0, 2, 3}));
  EXPECT_EQ(voxelFirstPoints(points, {4, 1, 2}, 1.0), (std::vector<std::size_t>{4, 1}));
  EXPECT_TRUE(voxelFirstPoints(points, {}, 1.0).empty());
}

TEST(VoxelAccumulator, KeyedPointsAverageByTheirKeysAndSkipTheUnkeyed) {
  const std::vector<Eigen::Vector3d> points = {{0.0, 0.0, 0.0}, {2.0, 0.0, 0.0}, {1.0, 1.0, 1.0}, {5.0, 5.0, 5.0}};
  const std::vector<std::optional<VoxelKey>> keys = {VoxelKey{0, 0, 0}, VoxelKey{0, 0, 0}, VoxelKey{1, 1, 1},
                                                     std::nullopt};
  VoxelAccumulator accumulator(1.0);
  accumulator.addKeyed(points, keys);
  EXPECT_EQ(accumulator.pointsAdded(), 3u);
  const std::vector<Eigen::Vector3d> out = accumulator.centroidPoints();
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0], Eigen::Vector3d(1.0, 0.0, 0.0));
  EXPECT_EQ(out[1], Eigen::Vector3d(1.0, 1.0, 1.0));
  EXPECT_FALSE(accumulator.centroids().hasIntensity());
  EXPECT_THROW(accumulator.addKeyed(points, {}), std::invalid_argument);
}

}  // namespace
}  // namespace mapstation::geometry
