// Real third-party clouds from ../shared/data/lidar (read-only; see each folder's README.md).
#include <gtest/gtest.h>

#include <algorithm>

#include "mapstation/io/kitti_bin.hpp"
#include "mapstation/io/point_cloud_io.hpp"
#include "point_cloud_test_helpers.hpp"
#include "test_data.hpp"

namespace mapstation {
namespace {

using geometry::PointCloud;

// small_gicp_pair/README.md: source.ply holds exactly the points of fast_gicp's 251371071.pcd.
TEST(RealClouds, SmallGicpPlyEqualsFastGicpPcd) {
  MAPSTATION_SHARED_DATA_OR_SKIP(ply, "lidar/small_gicp_pair/source.ply");
  MAPSTATION_SHARED_DATA_OR_SKIP(pcd, "lidar/fast_gicp_pair/251371071.pcd");
  io::ReadReport ply_report, pcd_report;
  const PointCloud a = io::readPointCloud(ply, &ply_report);
  const PointCloud b = io::readPointCloud(pcd, &pcd_report);
  ASSERT_EQ(a.size(), 69792u);
  ASSERT_EQ(b.size(), 69792u);
  EXPECT_EQ(ply_report.dropped_non_finite, 0u);
  EXPECT_EQ(pcd_report.dropped_non_finite, 0u);
  double max_difference = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    max_difference = std::max(max_difference, (a.points[i] - b.points[i]).cwiseAbs().maxCoeff());
  }
  EXPECT_EQ(max_difference, 0.0);
  // PLY calls it scalar_intensity, PCD intensity: both end up in `intensity`.
  ASSERT_TRUE(a.hasIntensity());
  ASSERT_TRUE(b.hasIntensity());
  EXPECT_EQ(a.intensity, b.intensity);
}

TEST(RealClouds, FastGicpTargetPcd) {
  MAPSTATION_SHARED_DATA_OR_SKIP(pcd, "lidar/fast_gicp_pair/251370668.pcd");
  const io::CloudFileInfo info = io::describePointCloud(pcd);
  EXPECT_EQ(info.point_count, 69088u);
  EXPECT_EQ(info.encoding, "PCD 0.7 binary");
  EXPECT_EQ(info.fields, (std::vector<std::string>{"x", "y", "z", "intensity"}));
  EXPECT_TRUE(info.warnings.empty());
  // The README's "range 0-52 m" holds for the source scan; this target scan reaches 77.572 m
  // (computed independently with Python's struct module from the raw float32 records).
  double max_range = 0.0;
  for (const auto& p : io::readPointCloud(pcd).points) max_range = std::max(max_range, p.norm());
  EXPECT_NEAR(max_range, 77.572, 1e-3);
}

// balm_realworld_30_59/README.md: 8 float fields, 82,616 points in full30, intensity 2-2955.
TEST(RealClouds, BalmPcdLoadsWithIntensity) {
  MAPSTATION_SHARED_DATA_OR_SKIP(pcd, "lidar/balm_realworld_30_59/full30.pcd");
  const io::CloudFileInfo info = io::describePointCloud(pcd);
  EXPECT_EQ(info.fields, (std::vector<std::string>{"x", "y", "z", "intensity", "normal_x", "normal_y", "normal_z",
                                                    "curvature"}));
  EXPECT_EQ(info.point_count + info.dropped_non_finite, 82616u);
  EXPECT_TRUE(info.has_intensity);
  const PointCloud cloud = io::readPointCloud(pcd);
  ASSERT_TRUE(cloud.hasIntensity());
  const auto [lo, hi] = std::minmax_element(cloud.intensity.begin(), cloud.intensity.end());
  EXPECT_GE(*lo, 2.0f);
  EXPECT_LE(*hi, 2955.0f);
  EXPECT_GT(*hi, *lo);
  // Ranges 0.5-49 m (README).
  double max_range = 0.0;
  for (const auto& p : cloud.points) max_range = std::max(max_range, p.norm());
  EXPECT_LT(max_range, 50.0);
  EXPECT_GT(max_range, 10.0);
}

// gtsam_points/README.md: every .bin is xyz-only float32 (12 B/point).
TEST(RealClouds, NewerCollegeRawBinIsXyzOnly) {
  MAPSTATION_SHARED_DATA_OR_SKIP(bin, "lidar/gtsam_points/newer_06/raw_00.bin");
  io::ReadReport report;
  const PointCloud cloud = io::readKittiBin(bin, io::KittiBinLayout::Xyz, &report);
  EXPECT_EQ(cloud.size() + report.dropped_non_finite, 301308u / 12u);
  EXPECT_FALSE(cloud.hasIntensity());
  // 301,308 bytes is no whole number of 16-byte records: the default layout refuses it.
  test::clouds::expectCloudError([&] { io::readPointCloud(bin); }, bin, "not a multiple of 16", "byte 301296");
}

TEST(RealClouds, KittiFrameNeedsTheExplicitXyzLayout) {
  MAPSTATION_SHARED_DATA_OR_SKIP(bin, "lidar/gtsam_points/kitti_00/000000.bin");
  io::CloudReadOptions options;
  options.kitti_layout = io::KittiBinLayout::Xyz;
  const PointCloud cloud = io::readPointCloud(bin, options);
  ASSERT_EQ(cloud.size(), 124668u);
  // README: the first point is (52.898, 0.023, 1.998).
  EXPECT_NEAR(cloud.points[0].x(), 52.898, 1e-3);
  EXPECT_NEAR(cloud.points[0].y(), 0.023, 1e-3);
  EXPECT_NEAR(cloud.points[0].z(), 1.998, 1e-3);
}

// pcl_registration/README.md: ASCII v0.7 and v.5 bunnies, binary_compressed room scans.
TEST(RealClouds, PclRegistrationPcdsLoad) {
  const struct {
    const char* name;
    std::size_t points;
    const char* encoding;
  } files[] = {
      {"bun0.pcd", 397, "PCD 0.7 ascii"},
      {"bun4.pcd", 361, "PCD .5 ascii"},
      {"bunny.pcd", 397, "PCD .5 ascii"},
      {"room_scan1.pcd", 112586, "PCD 0.7 binary_compressed"},
      {"room_scan2.pcd", 112624, "PCD 0.7 binary_compressed"},
  };
  for (const auto& f : files) {
    SCOPED_TRACE(f.name);
    MAPSTATION_SHARED_DATA_OR_SKIP(pcd, std::string("lidar/pcl_registration/") + f.name);
    const io::CloudFileInfo info = io::describePointCloud(pcd);
    EXPECT_EQ(info.point_count + info.dropped_non_finite, f.points);
    EXPECT_EQ(info.encoding, f.encoding);
    EXPECT_FALSE(info.bounds.isEmpty());
  }
}

}  // namespace
}  // namespace mapstation
