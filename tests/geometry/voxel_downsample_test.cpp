// Hash-voxel downsampling: one centroid per voxel, fields averaged, across several clouds.
#include "mapstation/geometry/voxel_downsample.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>
#include <tuple>

namespace mapstation::geometry {
namespace {


PointCloud cloudOf(const std::vector<Eigen::Vector3d>& points) {
  PointCloud c;
  c.points = points;
  return c;
}

TEST(VoxelDownsampleTest, OneCentroidPerVoxel) {
  const PointCloud in = cloudOf({{0.1, 0.1, 0.1}, {0.3, 0.1, 0.1}, {0.2, 0.4, 0.1}, {1.5, 0.2, 0.2}});
  const PointCloud out = voxelDownsample(in, 1.0);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_TRUE(out.points[0].isApprox(Eigen::Vector3d(0.2, 0.2, 0.1), 1e-12));
  EXPECT_TRUE(out.points[1].isApprox(Eigen::Vector3d(1.5, 0.2, 0.2), 1e-12));
}

TEST(VoxelDownsampleTest, NegativeCoordinatesFloorToTheirOwnVoxel) {
  // Truncation toward zero would merge these two; floor keeps them apart.
  const PointCloud out = voxelDownsample(cloudOf({{-0.05, 0.0, 0.0}, {0.05, 0.0, 0.0}}), 0.1);
  EXPECT_EQ(out.size(), 2u);
}

TEST(VoxelDownsampleTest, FieldsAreAveragedLikeThePoints) {
  PointCloud in = cloudOf({{0.1, 0.1, 0.1}, {0.2, 0.2, 0.2}, {5.0, 5.0, 5.0}});
  in.intensity = {10.f, 20.f, 7.f};
  in.time = {1.0, 2.0, 3.0};
  in.rgb = {{{100, 200, 300}}, {{200, 100, 301}}, {{1, 2, 3}}};
  const PointCloud out = voxelDownsample(in, 0.5);
  ASSERT_EQ(out.size(), 2u);
  ASSERT_TRUE(out.isConsistent());
  EXPECT_FLOAT_EQ(out.intensity[0], 15.f);
  EXPECT_DOUBLE_EQ(out.time[0], 1.5);
  EXPECT_EQ(out.rgb[0][0], 150);
  EXPECT_EQ(out.rgb[0][1], 150);
  EXPECT_EQ(out.rgb[0][2], 301);  // 300.5 rounds away from zero
  EXPECT_FLOAT_EQ(out.intensity[1], 7.f);
}

TEST(VoxelDownsampleTest, SeveralCloudsMatchTheirConcatenation) {
  PointCloud a = cloudOf({{0.1, 0.1, 0.1}, {2.1, 0.1, 0.1}});
  a.intensity = {1.f, 2.f};
  PointCloud b = cloudOf({{0.3, 0.3, 0.3}, {-3.0, 0.0, 0.0}});
  b.intensity = {3.f, 4.f};
  VoxelAccumulator accumulator(1.0);
  accumulator.add(a);
  accumulator.add(b);
  PointCloud both = a;
  both.append(b);
  const PointCloud one_shot = voxelDownsample(both, 1.0);
  const PointCloud streamed = accumulator.centroids();
  ASSERT_EQ(streamed.size(), 3u);
  ASSERT_EQ(one_shot.size(), 3u);
  EXPECT_EQ(accumulator.pointsAdded(), 4u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_TRUE(streamed.points[i].isApprox(one_shot.points[i], 1e-12));
    EXPECT_FLOAT_EQ(streamed.intensity[i], one_shot.intensity[i]);
  }
  EXPECT_FLOAT_EQ(streamed.intensity[0], 2.f);
}

TEST(VoxelDownsampleTest, AFieldMissingFromOneCloudIsDropped) {
  PointCloud a = cloudOf({{0.1, 0.1, 0.1}});
  a.intensity = {1.f};
  const PointCloud b = cloudOf({{3.0, 0.0, 0.0}});
  VoxelAccumulator accumulator(1.0);
  accumulator.add(a);
  accumulator.add(PointCloud{});  // an empty cloud says nothing about fields
  accumulator.add(b);
  const PointCloud out = accumulator.centroids();
  EXPECT_EQ(out.size(), 2u);
  EXPECT_FALSE(out.hasIntensity());
  EXPECT_TRUE(out.isConsistent());
}

TEST(VoxelDownsampleTest, MatchesABruteForceGrouping) {
  PointCloud in;
  for (int i = 0; i < 500; ++i) {
    in.points.emplace_back(std::sin(i * 0.7) * 3.0, std::cos(i * 1.3) * 2.0, std::sin(i * 0.11) - 0.5);
  }
  const double size = 0.4;
  std::map<std::tuple<long, long, long>, std::pair<Eigen::Vector3d, int>> groups;
  for (const auto& p : in.points) {
    auto& g = groups[{static_cast<long>(std::floor(p.x() / size)), static_cast<long>(std::floor(p.y() / size)),
                      static_cast<long>(std::floor(p.z() / size))}];
    if (g.second == 0) g.first.setZero();
    g.first += p;
    ++g.second;
  }
  const PointCloud out = voxelDownsample(in, size);
  ASSERT_EQ(out.size(), groups.size());
  for (const auto& p : out.points) {
    const auto& g = groups.at({static_cast<long>(std::floor(p.x() / size)), static_cast<long>(std::floor(p.y() / size)),
                               static_cast<long>(std::floor(p.z() / size))});
    EXPECT_TRUE(p.isApprox(g.first / g.second, 1e-9));
  }
}

TEST(VoxelDownsampleTest, BadInputIsRefusedOrSkipped) {
  EXPECT_THROW(VoxelAccumulator(0.0), std::invalid_argument);
  EXPECT_THROW(VoxelAccumulator(-1.0), std::invalid_argument);
  EXPECT_THROW(VoxelAccumulator(std::numeric_limits<double>::quiet_NaN()), std::invalid_argument);
  EXPECT_THROW(voxelDownsample(cloudOf({{1e300, 0.0, 0.0}}), 0.01), std::invalid_argument);

  VoxelAccumulator accumulator(1.0);
  accumulator.add(cloudOf({{std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0}, {0.5, 0.5, 0.5},
                           {std::numeric_limits<double>::infinity(), 0.0, 0.0}}));
  EXPECT_EQ(accumulator.skippedNonFinite(), 2u);
  EXPECT_EQ(accumulator.voxelCount(), 1u);

  PointCloud inconsistent = cloudOf({{0.0, 0.0, 0.0}, {1.0, 1.0, 1.0}});
  inconsistent.intensity = {1.f};
  EXPECT_THROW(accumulator.add(inconsistent), std::invalid_argument);
}

}  // namespace
}  // namespace mapstation::geometry
