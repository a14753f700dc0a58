// describePointCloud: what `mapstation info` prints about a cloud file.
#include <gtest/gtest.h>

#include "mapstation/io/point_cloud_io.hpp"
#include "point_cloud_test_helpers.hpp"
#include "test_data.hpp"

namespace mapstation {
namespace {

using geometry::PointCloud;

TEST(DescribeCloud, PcdWithTimeReportsFieldsBoundsAndTimeSpan) {
  const auto file = test::freshTempDir("describe_pcd") / "scan.pcd";
  PointCloud cloud = test::clouds::syntheticCloud(100, 10.0, 5.0);
  cloud.rgb.clear();
  io::CloudWriteOptions options;
  options.pcd_encoding = io::PcdEncoding::BinaryCompressed;
  io::writePointCloud(file, cloud, options);

  const io::CloudFileInfo info = io::describePointCloud(file);
  EXPECT_EQ(info.format, io::CloudFormat::Pcd);
  EXPECT_EQ(info.encoding, "PCD 0.7 binary_compressed");
  EXPECT_EQ(info.fields, (std::vector<std::string>{"x", "y", "z", "intensity", "time"}));
  EXPECT_EQ(info.point_count, 100u);
  EXPECT_EQ(info.file_bytes, std::filesystem::file_size(file));
  EXPECT_TRUE(info.has_intensity);
  EXPECT_FALSE(info.has_rgb);
  ASSERT_TRUE(info.time_min && info.time_max);
  EXPECT_DOUBLE_EQ(*info.time_min, 5.0);
  EXPECT_DOUBLE_EQ(*info.time_max, 5.0 + 0.1 * 99 / 100);
  EXPECT_TRUE(info.bounds.contains(cloud.points[0].cast<float>().cast<double>()));
  EXPECT_TRUE(info.warnings.empty());
  const std::string text = info.summary();
  EXPECT_NE(text.find("format: PCD 0.7 binary_compressed\n"), std::string::npos) << text;
  EXPECT_NE(text.find("points: 100\n"), std::string::npos) << text;
  EXPECT_NE(text.find("time: 5.000000 .. 5.099000 (span 0.099000)"), std::string::npos) << text;
}

TEST(DescribeCloud, LasNamesVersionFormatAndColour) {
  const auto file = test::freshTempDir("describe_las") / "survey.las";
  io::CloudWriteOptions options;
  options.las_version_minor = 4;
  options.las_point_format = 7;
  io::writePointCloud(file, test::clouds::syntheticCloud(30), options);
  const io::CloudFileInfo info = io::describePointCloud(file);
  EXPECT_EQ(info.encoding, "LAS 1.4 point format 7 (36 B/point)");
  EXPECT_EQ(info.point_count, 30u);
  EXPECT_TRUE(info.has_rgb);
  EXPECT_TRUE(info.time_min.has_value());
  ASSERT_GE(info.fields.size(), 3u);
  EXPECT_EQ(info.fields.back(), "blue");
}

TEST(DescribeCloud, NanPointsAndEmptyClouds) {
  io::CloudFileInfo info = io::describePointCloud(test::testDataFile("clouds/nan_points.pcd"));
  EXPECT_EQ(info.encoding, "PCD 0.7 ascii");
  EXPECT_EQ(info.point_count, 4u);
  EXPECT_EQ(info.dropped_non_finite, 2u);
  EXPECT_FALSE(info.time_min.has_value());
  EXPECT_EQ(info.warnings, (std::vector<std::string>{"dropped 2 points with NaN/Inf coordinates"}));
  EXPECT_NE(info.summary().find("points: 4 (2 with NaN/Inf coordinates dropped)"), std::string::npos);

  const auto file = test::freshTempDir("describe_empty") / "empty.bin";
  io::writePointCloud(file, PointCloud{});
  info = io::describePointCloud(file);
  EXPECT_TRUE(info.empty());
  EXPECT_TRUE(info.bounds.isEmpty());
  EXPECT_EQ(info.encoding, "KITTI bin x y z intensity (float32, 16 B/point)");
  EXPECT_EQ(info.warnings, (std::vector<std::string>{"the file holds no points"}));
  EXPECT_EQ(info.summary().find("bounds:"), std::string::npos);
}

TEST(DescribeCloud, KittiLayoutComesFromTheOptions) {
  const auto file = test::freshTempDir("describe_kitti") / "000001.bin";
  io::writePointCloud(file, test::clouds::syntheticCloud(48));  // 48 × 16 B = 64 × 12 B
  io::CloudReadOptions options;
  options.kitti_layout = io::KittiBinLayout::Xyz;
  EXPECT_EQ(io::describePointCloud(file).point_count, 48u);
  const io::CloudFileInfo xyz = io::describePointCloud(file, options);
  EXPECT_EQ(xyz.point_count, 64u);
  EXPECT_EQ(xyz.fields, (std::vector<std::string>{"x", "y", "z"}));
}

}  // namespace
}  // namespace mapstation
