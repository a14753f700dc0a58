#include <gtest/gtest.h>

#include <limits>

#include "mapstation/geometry/point_cloud.hpp"

using mapstation::geometry::PointCloud;

TEST(PointCloud, RemoveNonFiniteKeepsFieldsAligned) {
  PointCloud c;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  c.points = {{0, 0, 0}, {nan, 0, 0}, {1, 2, 3}, {0, inf, 0}, {4, 5, 6}};
  c.intensity = {1, 2, 3, 4, 5};
  c.time = {0.1, 0.2, 0.3, 0.4, 0.5};
  EXPECT_TRUE(c.isConsistent());
  EXPECT_EQ(c.removeNonFinite(), 2u);
  ASSERT_EQ(c.size(), 3u);
  EXPECT_EQ(c.intensity, (std::vector<float>{1, 3, 5}));
  EXPECT_EQ(c.time, (std::vector<double>{0.1, 0.3, 0.5}));
  EXPECT_TRUE(c.isConsistent());
  EXPECT_EQ(c.bounds().max(), Eigen::Vector3d(4, 5, 6));
}

TEST(PointCloud, AppendKeepsOnlyCommonFields) {
  PointCloud a, b;
  a.points = {{0, 0, 0}};
  a.intensity = {1};
  a.time = {0.0};
  b.points = {{1, 1, 1}};
  b.intensity = {2};
  PointCloud empty;
  empty.append(a);
  EXPECT_EQ(empty.intensity.size(), 1u);
  a.append(b);
  EXPECT_EQ(a.size(), 2u);
  EXPECT_EQ(a.intensity.size(), 2u);
  EXPECT_TRUE(a.time.empty());
  EXPECT_TRUE(a.isConsistent());
  PointCloud inconsistent;
  inconsistent.points = {{0, 0, 0}};
  inconsistent.time = {1, 2};
  EXPECT_FALSE(inconsistent.isConsistent());
}
