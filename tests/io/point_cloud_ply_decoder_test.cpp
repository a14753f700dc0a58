// Our PLY decoder (core/io/src/ply_body.cpp) on hand-made files: every scalar type in both byte
// orders, list properties inside the vertex element and in other elements before and after it,
// ASCII and binary; and the ways binary and ASCII data go wrong (truncated inside an item or a
// list, a negative list length, an integer its type cannot hold).
#include <gtest/gtest.h>

#include <cstdint>
#include <iomanip>
#include <string>

#include "../../core/io/src/little_endian.hpp"
#include "mapstation/io/point_cloud_io.hpp"
#include "point_cloud_test_helpers.hpp"
#include "test_data.hpp"

namespace mapstation {
namespace {

namespace fs = std::filesystem;
using test::clouds::expectCloudError;
using test::clouds::writeBytes;

// Binary values appended in the file's byte order.
class BinaryData {
 public:
  explicit BinaryData(bool big_endian) : big_endian_(big_endian) {}

  template <typename T>
  BinaryData& put(T value) {
    unsigned char bytes[sizeof(T)];
    io::detail::storeLittleEndian(bytes, value);
    if (big_endian_) {
      for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(bytes[i], bytes[sizeof(T) - 1 - i]);
    }
    bytes_.append(reinterpret_cast<const char*>(bytes), sizeof bytes);
    return *this;
  }
  const std::string& bytes() const { return bytes_; }

 private:
  bool big_endian_;
  std::string bytes_;
};

// A face element (with a list) before the vertices, a list inside each vertex, and a range grid
// (a list of ints) after them: every element and list must be walked to find the vertices.
const char* const kLayoutHeader =
    "element face 2\n"
    "property list uchar int vertex_indices\n"
    "property short flags\n"
    "element vertex 3\n"
    "property char c\n"
    "property double x\n"
    "property list ushort float normals\n"
    "property float y\n"
    "property int z\n"
    "property uint t\n"
    "property uchar intensity\n"
    "element range_grid 3\n"
    "property list uchar int vertex_indices\n"
    "end_header\n";

std::string binaryLayoutFile(bool big_endian) {
  BinaryData d(big_endian);
  d.put<std::uint8_t>(3).put<std::int32_t>(0).put<std::int32_t>(1).put<std::int32_t>(2).put<std::int16_t>(-7);
  d.put<std::uint8_t>(0).put<std::int16_t>(9);  // an empty list
  const double xs[] = {1.5, -2.25, 1e300};
  const float ys[] = {0.5f, -0.125f, 3.0e38f};
  const std::int32_t zs[] = {-2147483647 - 1, 0, 2147483647};
  const std::uint32_t ts[] = {0u, 4000000000u, 17u};
  const std::uint8_t is[] = {0, 255, 128};
  for (int i = 0; i < 3; ++i) {
    d.put<std::int8_t>(static_cast<std::int8_t>(-100 + i)).put(xs[i]);
    d.put<std::uint16_t>(static_cast<std::uint16_t>(i));  // i normals
    for (int k = 0; k < i; ++k) d.put<float>(9.0f);
    d.put(ys[i]).put(zs[i]).put(ts[i]).put(is[i]);
  }
  for (int i = 0; i < 3; ++i) d.put<std::uint8_t>(1).put<std::int32_t>(i);
  return std::string("ply\nformat ") + (big_endian ? "binary_big_endian" : "binary_little_endian") +
         " 1.0\ncomment hand-made\n" + kLayoutHeader + d.bytes();
}

void expectLayoutValues(const geometry::PointCloud& cloud) {
  ASSERT_EQ(cloud.size(), 3u);
  ASSERT_TRUE(cloud.hasIntensity());
  ASSERT_TRUE(cloud.hasTime());
  EXPECT_EQ(cloud.points[0], Eigen::Vector3d(1.5, 0.5, -2147483648.0));
  EXPECT_EQ(cloud.points[1], Eigen::Vector3d(-2.25, -0.125, 0.0));
  EXPECT_EQ(cloud.points[2], Eigen::Vector3d(1e300, static_cast<double>(3.0e38f), 2147483647.0));
  EXPECT_EQ(cloud.time[1], 4000000000.0);
  EXPECT_EQ(cloud.time[2], 17.0);
  EXPECT_EQ(cloud.intensity[0], 0.0f);
  EXPECT_EQ(cloud.intensity[1], 255.0f);
  EXPECT_EQ(cloud.intensity[2], 128.0f);
}

TEST(PlyDecoder, BinaryListsAndElementsAroundTheVerticesInBothByteOrders) {
  const auto dir = test::freshTempDir("ply_decoder_binary");
  for (bool big_endian : {false, true}) {
    SCOPED_TRACE(big_endian ? "big endian" : "little endian");
    const fs::path file = dir / (big_endian ? "be.ply" : "le.ply");
    writeBytes(file, binaryLayoutFile(big_endian));
    expectLayoutValues(io::readPointCloud(file));
    const io::CloudFileInfo info = io::describePointCloud(file);
    EXPECT_EQ(info.encoding, big_endian ? "PLY binary_big_endian 1.0" : "PLY binary_little_endian 1.0");
    EXPECT_EQ(info.point_count, 3u);
  }
}

TEST(PlyDecoder, AsciiListsAndElementsAroundTheVertices) {
  const auto dir = test::freshTempDir("ply_decoder_ascii");
  const std::string data =
      "3 0 1 2 -7\n"
      "0 9\n"
      "-100 1.5 0 0.5 -2147483648 0 0\n"
      "-99 -2.25 1 9 -0.125 0 4000000000 255\n"
      "-98 1e300 2 9 9 3e38 2147483647 17 128\n"
      "1 0\n1 1\n1 2\n";
  writeBytes(dir / "a.ply", std::string("ply\nformat ascii 1.0\n") + kLayoutHeader + data);
  expectLayoutValues(io::readPointCloud(dir / "a.ply"));
}

void expectReadsBackAsWritten(const fs::path& file, const geometry::PointCloud& cloud, bool binary, bool doubles) {
  io::CloudWriteOptions options;
  options.ply_binary = binary;
  options.pcd_ply_double_coordinates = doubles;
  io::writePointCloud(file, cloud, options);
  const geometry::PointCloud read = io::readPointCloud(file);
  ASSERT_EQ(read.size(), cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    // float32 coordinates hold the nearest float of each value. One coordinate at a time: GCC 12
    // at -O2/-O3 vectorizes a Vector3d built of (double)(float) casts and drops the rounding of
    // x and y (seen here; -fno-tree-slp-vectorize avoids it).
    for (int k = 0; k < 3; ++k) {
      const double expected = doubles ? cloud.points[i][k] : static_cast<double>(static_cast<float>(cloud.points[i][k]));
      ASSERT_EQ(read.points[i][k], expected) << std::setprecision(17) << file << " point " << i << " axis " << k;
    }
    ASSERT_EQ(read.intensity[i], cloud.intensity[i]);
    ASSERT_EQ(read.time[i], cloud.time[i]);
  }
}

TEST(PlyDecoder, WhatOurWriterWritesReadsBackExactly) {
  const auto dir = test::freshTempDir("ply_decoder_roundtrip");
  const geometry::PointCloud cloud = test::clouds::syntheticCloud(2000, 50.0, 1.7e9);
  expectReadsBackAsWritten(dir / "ascii_float.ply", cloud, false, false);
  expectReadsBackAsWritten(dir / "ascii_double.ply", cloud, false, true);
  expectReadsBackAsWritten(dir / "binary_float.ply", cloud, true, false);
  expectReadsBackAsWritten(dir / "binary_double.ply", cloud, true, true);
}

TEST(PlyDecoder, BytesAfterTheLastElementAreIgnored) {
  const auto dir = test::freshTempDir("ply_decoder_trailing");
  writeBytes(dir / "t.ply", binaryLayoutFile(false) + "trailing bytes");
  expectLayoutValues(io::readPointCloud(dir / "t.ply"));
}

TEST(PlyDecoder, BinaryDataEndingInsideAnItemOrAList) {
  const auto dir = test::freshTempDir("ply_decoder_truncated");
  const std::string whole = binaryLayoutFile(false);
  // The range grid's 3 lists take 15 bytes: cut inside its second list's values.
  writeBytes(dir / "list.ply", whole.substr(0, whole.size() - 7));
  expectCloudError([&] { io::readPointCloud(dir / "list.ply"); }, dir / "list.ply", "binary data ends inside", "byte");
  // The fixed parts still fit; the vertices' normals lists make the data run out.
  const std::string header = std::string("ply\nformat binary_little_endian 1.0\n") +
                             "element vertex 2\nproperty list uchar double n\nproperty float x\n"
                             "property float y\nproperty float z\nend_header\n";
  BinaryData d(false);
  d.put<std::uint8_t>(200).put(1.0f).put(2.0f).put(3.0f);  // claims 200 doubles, has 13 bytes after it
  d.put<std::uint8_t>(0).put(1.0f).put(2.0f).put(3.0f);
  writeBytes(dir / "long_list.ply", header + d.bytes());
  expectCloudError([&] { io::readPointCloud(dir / "long_list.ply"); }, dir / "long_list.ply",
                   "binary data ends inside a list", "byte");
}

TEST(PlyDecoder, NegativeBinaryListLength) {
  const auto dir = test::freshTempDir("ply_decoder_negative_list");
  const std::string header = std::string("ply\nformat binary_little_endian 1.0\n") +
                             "element vertex 1\nproperty float x\nproperty float y\nproperty float z\n"
                             "element face 1\nproperty list char int vertex_indices\nend_header\n";
  BinaryData d(false);
  d.put(1.0f).put(2.0f).put(3.0f).put<std::int8_t>(-1).put<std::int32_t>(0);
  writeBytes(dir / "n.ply", header + d.bytes());
  // The count is the byte after the vertex's 12.
  expectCloudError([&] { io::readPointCloud(dir / "n.ply"); }, dir / "n.ply",
                   "list 'vertex_indices' has a negative length", "byte " + std::to_string(header.size() + 12));
}

TEST(PlyDecoder, AsciiIntegersOutsideTheirType) {
  const auto dir = test::freshTempDir("ply_decoder_ascii_range");
  const std::string header = "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
                             "property float z\n";
  struct Case {
    const char* property;
    const char* value;
    const char* problem;
  } cases[] = {
      {"property uchar intensity\n", "256", "value 256 for property 'intensity' is out of range of type uchar"},
      {"property uchar intensity\n", "-1", "out of range of type uchar"},
      {"property char c\n", "-129", "out of range of type char"},
      {"property short s\n", "32768", "out of range of type short"},
      {"property uint t\n", "4294967296", "out of range of type uint"},
      {"property int i\n", "99999999999999999999", "out of range of type int"},
      {"property int i\n", "1.5", "expected an integer for property 'i'"},
      {"property list uchar int l\n", "-1", "out of range of type uchar"},
      {"property list uchar int l\n", "3 1 2", "list 'l' claims 3 values, the line has 2 left"},
  };
  int i = 0;
  for (const auto& c : cases) {
    const fs::path file = dir / ("r" + std::to_string(i++) + ".ply");
    writeBytes(file, header + c.property + "end_header\n1 2 3 " + c.value + "\n");
    SCOPED_TRACE(c.property + std::string(c.value));
    expectCloudError([&] { io::readPointCloud(file); }, file, c.problem, "line 9");
  }
  // Their largest values are read.
  writeBytes(dir / "max.ply", header + "property uint t\nproperty char c\nend_header\n1 2 3 4294967295 -128\n");
  const geometry::PointCloud cloud = io::readPointCloud(dir / "max.ply");
  ASSERT_TRUE(cloud.hasTime());
  EXPECT_EQ(cloud.time[0], 4294967295.0);
}

}  // namespace
}  // namespace mapstation
