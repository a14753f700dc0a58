// Write → read round trips for every cloud format and variant.
#include <gtest/gtest.h>

#include <cstring>

#include "mapstation/io/las.hpp"
#include "mapstation/io/point_cloud_io.hpp"
#include "point_cloud_test_helpers.hpp"
#include "test_data.hpp"

namespace mapstation {
namespace {

using geometry::PointCloud;
using io::CloudWriteOptions;
using io::PcdEncoding;
using test::clouds::expectCloudError;
using test::clouds::readBytes;
using test::clouds::syntheticCloud;

// float32 storage: the read value is exactly the float nearest the written one.
void expectFloat32Copy(const PointCloud& written, const PointCloud& read) {
  ASSERT_EQ(read.size(), written.size());
  for (std::size_t i = 0; i < written.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      ASSERT_EQ(read.points[i][k], static_cast<double>(static_cast<float>(written.points[i][k]))) << "point " << i;
    }
  }
}

void expectSameFields(const PointCloud& written, const PointCloud& read) {
  EXPECT_EQ(read.intensity, written.intensity);
  EXPECT_EQ(read.time, written.time);
  EXPECT_TRUE(read.isConsistent());
}

PointCloud withoutRgb(PointCloud c) {
  c.rgb.clear();
  return c;
}

class PcdRoundTrip : public ::testing::TestWithParam<PcdEncoding> {};

TEST_P(PcdRoundTrip, KeepsPointsIntensityAndTime) {
  const auto dir = test::freshTempDir("pcd_roundtrip");
  const auto file = dir / "cloud.pcd";
  // Absolute times (1.6e9 s) check that time is stored as float64, not float32.
  const PointCloud cloud = withoutRgb(syntheticCloud(500, 50.0, 1.6e9));
  CloudWriteOptions options;
  options.pcd_encoding = GetParam();
  io::writePointCloud(file, cloud, options);
  EXPECT_FALSE(std::filesystem::exists(file.string() + ".tmp"));

  const std::string names[] = {"ascii", "binary", "binary_compressed"};
  const std::string bytes = readBytes(file);
  EXPECT_NE(bytes.find("\nDATA " + names[static_cast<int>(GetParam())] + "\n"), std::string::npos);

  io::ReadReport report;
  const PointCloud read = io::readPointCloud(file, &report);
  expectFloat32Copy(cloud, read);
  expectSameFields(cloud, read);
  EXPECT_FALSE(read.hasRgb());
  EXPECT_EQ(report.dropped_non_finite, 0u);
  EXPECT_TRUE(report.warnings.empty());
}

TEST_P(PcdRoundTrip, DoubleCoordinatesAreExact) {
  const auto file = test::freshTempDir("pcd_double") / "utm.pcd";
  PointCloud cloud = withoutRgb(syntheticCloud(200));
  for (auto& p : cloud.points) p += Eigen::Vector3d(500000.123456789, 5400000.987654321, 250.5);
  CloudWriteOptions options;
  options.pcd_encoding = GetParam();
  options.pcd_ply_double_coordinates = true;
  io::writePointCloud(file, cloud, options);
  const PointCloud read = io::readPointCloud(file);
  ASSERT_EQ(read.size(), cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) ASSERT_EQ(read.points[i], cloud.points[i]) << i;
}

INSTANTIATE_TEST_SUITE_P(Encodings, PcdRoundTrip,
                         ::testing::Values(PcdEncoding::Ascii, PcdEncoding::Binary, PcdEncoding::BinaryCompressed));

class PlyRoundTrip : public ::testing::TestWithParam<bool> {};

TEST_P(PlyRoundTrip, KeepsPointsIntensityAndTime) {
  const auto file = test::freshTempDir("ply_roundtrip") / "cloud.ply";
  const PointCloud cloud = withoutRgb(syntheticCloud(400, 20.0, 12.5));
  CloudWriteOptions options;
  options.ply_binary = GetParam();
  io::writePointCloud(file, cloud, options);
  const std::string bytes = readBytes(file);
  EXPECT_EQ(bytes.rfind(GetParam() ? "ply\nformat binary_little_endian 1.0\n" : "ply\nformat ascii 1.0\n", 0), 0u)
      << bytes.substr(0, 60);
  const PointCloud read = io::readPointCloud(file);
  expectFloat32Copy(cloud, read);
  expectSameFields(cloud, read);
}

INSTANTIATE_TEST_SUITE_P(BinaryAndAscii, PlyRoundTrip, ::testing::Bool());

struct LasCase {
  int minor;
  int format;
};

class LasRoundTrip : public ::testing::TestWithParam<LasCase> {};

TEST_P(LasRoundTrip, KeepsWhatTheFormatHoldsWithinTheScale) {
  const auto [minor, format] = GetParam();
  const auto file = test::freshTempDir("las_roundtrip") / "cloud.las";
  // GPS-like absolute times and coordinates away from the origin exercise offset and scale.
  PointCloud cloud = syntheticCloud(300, 80.0, 1.3e9 + 0.123456);
  for (auto& p : cloud.points) p += Eigen::Vector3d(651234.5, 5123456.25, 312.0);
  CloudWriteOptions options;
  options.las_version_minor = minor;
  options.las_point_format = format;
  options.las_scale = 0.001;

  std::string why;
  if (!io::lasFormatAllowed(minor, format, &why)) {
    expectCloudError([&] { io::writePointCloud(file, cloud, options); }, file, "needs LAS 1.4");
    EXPECT_FALSE(std::filesystem::exists(file));
    return;
  }
  io::writePointCloud(file, cloud, options);

  const io::LasHeader header = io::readLasHeader(file);
  EXPECT_EQ(header.version_major, 1);
  EXPECT_EQ(header.version_minor, minor);
  EXPECT_EQ(header.point_format, format);
  EXPECT_EQ(header.point_count, cloud.size());
  EXPECT_EQ(header.record_length, io::lasStandardRecordLength(format));
  EXPECT_EQ(header.system_id, "MapStation");
  const Eigen::Vector3d floor_min = cloud.bounds().min().array().floor();
  EXPECT_EQ(header.offset, floor_min);
  EXPECT_EQ(header.scale, Eigen::Vector3d::Constant(0.001));
  EXPECT_TRUE((header.min.array() <= cloud.bounds().min().array() + 0.0005).all());
  EXPECT_TRUE((header.max.array() >= cloud.bounds().max().array() - 0.0005).all());

  const PointCloud read = io::readPointCloud(file);
  ASSERT_EQ(read.size(), cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    ASSERT_LE((read.points[i] - cloud.points[i]).cwiseAbs().maxCoeff(), 0.0005 + 1e-9) << "point " << i;
  }
  EXPECT_EQ(read.intensity, cloud.intensity);
  if (header.hasGpsTime()) {
    EXPECT_EQ(read.time, cloud.time);
  } else {
    EXPECT_FALSE(read.hasTime());
  }
  if (header.hasRgb()) {
    EXPECT_EQ(read.rgb, cloud.rgb);
  } else {
    EXPECT_FALSE(read.hasRgb());
  }

  // LAS 1.4: the 64-bit count is the real one; formats 6-10 must leave the legacy count 0.
  const std::string bytes = readBytes(file);
  std::uint32_t legacy = 0;
  std::memcpy(&legacy, bytes.data() + 107, 4);
  EXPECT_EQ(legacy, format >= 6 ? 0u : cloud.size());
  if (minor == 4) {
    std::uint64_t count64 = 0;
    std::memcpy(&count64, bytes.data() + 247, 8);
    EXPECT_EQ(count64, cloud.size());
  }
}

std::vector<LasCase> allLasCases() {
  std::vector<LasCase> cases;
  for (int minor : {2, 3, 4}) {
    for (int format : {0, 1, 2, 3, 6, 7, 8}) cases.push_back({minor, format});
  }
  return cases;
}

INSTANTIATE_TEST_SUITE_P(VersionsAndFormats, LasRoundTrip, ::testing::ValuesIn(allLasCases()),
                         [](const auto& info) {
                           return "v1_" + std::to_string(info.param.minor) + "_format" +
                                  std::to_string(info.param.format);
                         });

TEST(LasWrite, RefusesWaveformFormatsAndBadScale) {
  const auto file = test::freshTempDir("las_refuse") / "cloud.las";
  const PointCloud cloud = syntheticCloud(10);
  CloudWriteOptions options;
  options.las_point_format = 4;
  expectCloudError([&] { io::writePointCloud(file, cloud, options); }, file, "waveforms");
  options.las_point_format = 1;
  options.las_scale = 0.0;
  expectCloudError([&] { io::writePointCloud(file, cloud, options); }, file, "scale must be positive");
  options.las_scale = 0.001;
  options.las_version_minor = 1;
  expectCloudError([&] { io::writePointCloud(file, cloud, options); }, file, "cannot be written");
  EXPECT_FALSE(std::filesystem::exists(file));
}

TEST(LasWrite, CoordinateBeyondInt32AtThisScaleFailsAndKeepsTheOldFile) {
  const auto dir = test::freshTempDir("las_overflow");
  const auto file = dir / "cloud.las";
  const PointCloud good = syntheticCloud(10);
  io::writePointCloud(file, good);
  const std::string before = readBytes(file);

  PointCloud far = good;
  far.points.back() = Eigen::Vector3d(3.0e6, 0.0, 0.0);  // 3,000 km from the others at 1 mm
  expectCloudError([&] { io::writePointCloud(file, far); }, file, "int32 overflow");
  EXPECT_EQ(readBytes(file), before);
  EXPECT_FALSE(std::filesystem::exists(file.string() + ".tmp"));

  PointCloud with_nan = good;
  with_nan.points[3].x() = std::nan("");
  expectCloudError([&] { io::writePointCloud(file, with_nan); }, file, "cannot store NaN/Inf");
  EXPECT_EQ(readBytes(file), before);
}

TEST(LasWrite, IntensityIsRoundedAndClampedToUint16) {
  const auto file = test::freshTempDir("las_intensity") / "cloud.las";
  PointCloud cloud;
  cloud.points = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}};
  cloud.intensity = {-5.0f, 12.4f, 12.6f, 1.0e6f};
  io::writePointCloud(file, cloud);
  EXPECT_EQ(io::readPointCloud(file).intensity, (std::vector<float>{0.0f, 12.0f, 13.0f, 65535.0f}));
}

class KittiRoundTrip : public ::testing::TestWithParam<io::KittiBinLayout> {};

TEST_P(KittiRoundTrip, KeepsFloat32Points) {
  const auto file = test::freshTempDir("kitti_roundtrip") / "000000.bin";
  const PointCloud cloud = syntheticCloud(256);
  CloudWriteOptions write_options;
  write_options.kitti_layout = GetParam();
  io::writePointCloud(file, cloud, write_options);
  EXPECT_EQ(std::filesystem::file_size(file), cloud.size() * io::kittiBinRecordSize(GetParam()));

  io::CloudReadOptions read_options;
  read_options.kitti_layout = GetParam();
  const PointCloud read = io::readPointCloud(file, read_options);
  expectFloat32Copy(cloud, read);
  if (GetParam() == io::KittiBinLayout::XyzIntensity) {
    EXPECT_EQ(read.intensity, cloud.intensity);
  } else {
    EXPECT_FALSE(read.hasIntensity());
  }
  EXPECT_FALSE(read.hasTime());
}

INSTANTIATE_TEST_SUITE_P(Layouts, KittiRoundTrip,
                         ::testing::Values(io::KittiBinLayout::XyzIntensity, io::KittiBinLayout::Xyz));

// An empty cloud is a valid file in every format and reads back as 0 points.
TEST(EmptyCloud, WritesAndReadsInEveryFormat) {
  const auto dir = test::freshTempDir("empty_cloud");
  const PointCloud empty;
  for (const char* name : {"e_ascii.pcd", "e_binary.pcd", "e_compressed.pcd", "e.ply", "e_ascii.ply", "e.las", "e.bin"}) {
    SCOPED_TRACE(name);
    const std::string n = name;
    CloudWriteOptions options;
    options.pcd_encoding = n == "e_ascii.pcd" ? PcdEncoding::Ascii
                           : n == "e_compressed.pcd" ? PcdEncoding::BinaryCompressed : PcdEncoding::Binary;
    options.ply_binary = n != "e_ascii.ply";
    io::writePointCloud(dir / name, empty, options);
    io::ReadReport report;
    EXPECT_EQ(io::readPointCloud(dir / name, &report).size(), 0u);
    EXPECT_EQ(report.dropped_non_finite, 0u);
  }
}

TEST(WritePointCloud, RefusesUnknownExtensions) {
  const auto dir = test::freshTempDir("write_refuse");
  const PointCloud cloud = syntheticCloud(3);
  expectCloudError([&] { io::writePointCloud(dir / "c.xyz", cloud); }, dir / "c.xyz", "supported: .pcd, .ply, .las, .laz, .bin");
  EXPECT_TRUE(std::filesystem::is_empty(dir));
}

}  // namespace
}  // namespace mapstation
