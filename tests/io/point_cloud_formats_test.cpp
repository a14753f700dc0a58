// Reading crafted files with known values: big-endian PLY, LAS with extra bytes, hand-made LAS
// headers, and the format/extension helpers.
#include <gtest/gtest.h>

#include "mapstation/io/las.hpp"
#include "mapstation/io/point_cloud_io.hpp"
#include "point_cloud_test_helpers.hpp"
#include "test_data.hpp"

namespace mapstation {
namespace {

using geometry::PointCloud;
using test::clouds::expectCloudError;

TEST(CloudFormat, FromExtensionIgnoresCase) {
  EXPECT_EQ(io::cloudFormatFromPath("a/b.PCD"), io::CloudFormat::Pcd);
  EXPECT_EQ(io::cloudFormatFromPath("scan.Ply"), io::CloudFormat::Ply);
  EXPECT_EQ(io::cloudFormatFromPath("survey.LAS"), io::CloudFormat::Las);
  EXPECT_EQ(io::cloudFormatFromPath("000000.bin"), io::CloudFormat::KittiBin);
  EXPECT_STREQ(io::cloudFormatName(io::CloudFormat::KittiBin), "KITTI bin");
  EXPECT_EQ(io::cloudFormatFromPath("x.LAZ"), io::CloudFormat::Laz);
  EXPECT_STREQ(io::cloudFormatName(io::CloudFormat::Laz), "LAZ");
  expectCloudError([] { io::cloudFormatFromPath("x.e57"); }, "x.e57", "unknown point cloud extension '.e57'");
}

TEST(PlyRead, BigEndianDoublesUshortIntensityAndFloatTime) {
  const auto file = test::testDataFile("clouds/big_endian.ply");
  const PointCloud cloud = io::readPointCloud(file);
  ASSERT_EQ(cloud.size(), 3u);
  EXPECT_EQ(cloud.points[0], Eigen::Vector3d(1.5, -2.25, 3.0));
  EXPECT_EQ(cloud.points[1], Eigen::Vector3d(-4.0, 5.5, 0.125));
  EXPECT_EQ(cloud.points[2], Eigen::Vector3d(1e3, 2e3, -3e3));
  EXPECT_EQ(cloud.intensity, (std::vector<float>{100.0f, 200.0f, 65535.0f}));
  ASSERT_EQ(cloud.time.size(), 3u);
  EXPECT_EQ(cloud.time[1], static_cast<double>(0.05f));
  EXPECT_EQ(cloud.time[2], static_cast<double>(0.1f));
}

void expectCraftedLasPoints(const PointCloud& cloud) {
  ASSERT_EQ(cloud.size(), 3u);
  // scale 0.01, offset (100, 200, 0); stored integers (0,0,0), (50,60,70), (100,100,100).
  EXPECT_NEAR((cloud.points[0] - Eigen::Vector3d(100.0, 200.0, 0.0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((cloud.points[1] - Eigen::Vector3d(100.5, 200.6, 0.7)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((cloud.points[2] - Eigen::Vector3d(101.0, 201.0, 1.0)).norm(), 0.0, 1e-12);
  EXPECT_EQ(cloud.intensity, (std::vector<float>{10.0f, 20.0f, 30.0f}));
  EXPECT_EQ(cloud.time, (std::vector<double>{1.0, 2.0, 3.0}));
  EXPECT_FALSE(cloud.hasRgb());
}

TEST(LasRead, CraftedLas12Format1) {
  const auto file = test::testDataFile("clouds/three_points_1_2_format1.las");
  const io::LasHeader h = io::readLasHeader(file);
  EXPECT_EQ(h.version_minor, 2);
  EXPECT_EQ(h.point_format, 1);
  EXPECT_EQ(h.record_length, 28);
  EXPECT_EQ(h.point_count, 3u);
  EXPECT_EQ(h.header_size, 227);
  EXPECT_EQ(h.offset_to_points, 227u);
  EXPECT_EQ(h.system_id, "crafted");
  EXPECT_EQ(h.creation_year, 2024);
  EXPECT_EQ(h.scale, Eigen::Vector3d::Constant(0.01));
  EXPECT_EQ(h.offset, Eigen::Vector3d(100.0, 200.0, 0.0));
  EXPECT_EQ(h.min, Eigen::Vector3d(100.0, 200.0, 0.0));
  EXPECT_EQ(h.max, Eigen::Vector3d(101.0, 201.0, 1.0));
  expectCraftedLasPoints(io::readPointCloud(file));
}

TEST(LasRead, ExtraBytesPerRecordAreSkipped) {
  const auto file = test::testDataFile("clouds/extra_bytes_format1.las");
  const io::LasHeader h = io::readLasHeader(file);
  EXPECT_EQ(h.record_length, 34);
  EXPECT_EQ(io::lasFieldNames(h).back(), "extra_bytes(6)");
  expectCraftedLasPoints(io::readPointCloud(file));
}

TEST(LasRead, VlrsBeforeThePointsAreWalkedAndSkipped) {
  // Insert one 10-byte VLR between the header and the points of the crafted file.
  const auto source = test::testDataFile("clouds/three_points_1_2_format1.las");
  const auto file = test::freshTempDir("las_vlr") / "with_vlr.las";
  std::string bytes = test::clouds::readBytes(source);
  std::string vlr(54 + 10, '\0');
  vlr.replace(2, 7, "crafted");
  vlr[20] = 10;  // record length after header (uint16, little-endian)
  bytes.insert(227, vlr);
  const std::uint32_t offset = 227 + 64;
  for (int i = 0; i < 4; ++i) bytes[96 + i] = static_cast<char>((offset >> (8 * i)) & 0xff);
  bytes[100] = 1;  // VLR count
  test::clouds::writeBytes(file, bytes);
  EXPECT_EQ(io::readLasHeader(file).vlr_count, 1u);
  expectCraftedLasPoints(io::readPointCloud(file));

  // A VLR claiming more bytes than the gap before the points is an error at its end.
  bytes[227 + 20] = 100;
  test::clouds::writeBytes(file, bytes);
  expectCloudError([&] { io::readLasHeader(file); }, file, "runs past the point data offset", "byte");
}

TEST(LasFormats, AllowedCombinations) {
  std::string why;
  EXPECT_TRUE(io::lasFormatAllowed(2, 3));
  EXPECT_TRUE(io::lasFormatAllowed(4, 1));
  EXPECT_TRUE(io::lasFormatAllowed(4, 8));
  EXPECT_FALSE(io::lasFormatAllowed(3, 6, &why));
  EXPECT_EQ(why, "point format 6 needs LAS 1.4 (not 1.3)");
  EXPECT_FALSE(io::lasFormatAllowed(4, 9, &why));
  EXPECT_NE(why.find("waveforms"), std::string::npos);
  EXPECT_FALSE(io::lasFormatAllowed(4, 11, &why));
  EXPECT_EQ(io::lasStandardRecordLength(8), 38u);
  EXPECT_EQ(io::lasStandardRecordLength(4), 0u);
}

}  // namespace
}  // namespace mapstation
