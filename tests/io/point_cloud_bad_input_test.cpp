// Malformed cloud files: each must fail with an IoError naming the file, where, and the problem
// (never a crash, never a silently shorter cloud). Crafted files are in tests/data/clouds/
// (made by make_crafted_files.py); the rest are derived from good files in a temp folder.
#include <gtest/gtest.h>

#include <limits>

#include "mapstation/io/kitti_bin.hpp"
#include "mapstation/io/las.hpp"
#include "mapstation/io/point_cloud_io.hpp"
#include "point_cloud_test_helpers.hpp"
#include "test_data.hpp"

namespace mapstation {
namespace {

using geometry::PointCloud;
using test::clouds::expectCloudError;
using test::clouds::readBytes;
using test::clouds::writeBytes;

std::filesystem::path crafted(const std::string& name) { return test::testDataFile("clouds/" + name); }

void expectReadError(const std::filesystem::path& file, const std::string& problem, const std::string& location = "") {
  expectCloudError([&] { io::readPointCloud(file); }, file, problem, location);
}

TEST(BadPcd, TruncatedBinaryData) {
  expectReadError(crafted("truncated_binary.pcd"), "POINTS 10 × 12 bytes does not fit in the 50 bytes after the header",
                  "byte");
}

TEST(BadPcd, PointsLargerThanTheFile) {
  expectReadError(crafted("points_larger_than_file.pcd"), "POINTS 1000000000 × 12 bytes does not fit", "byte");
}

TEST(BadPcd, WrongDataKeyword) {
  expectReadError(crafted("wrong_data_keyword.pcd"), "unknown DATA encoding 'binary_lzma'", "line 11");
}

TEST(BadPcd, AsciiWrongColumnCount) {
  expectReadError(crafted("wrong_column_count.pcd"), "expected 3 values per point (FIELDS), found 2", "line 13");
}

TEST(BadPcd, HeaderInconsistencies) {
  const auto dir = test::freshTempDir("bad_pcd_header");
  struct Case {
    const char* header;
    const char* problem;
  } cases[] = {
      {"FIELDS x y z\nSIZE 4 4\nTYPE F F F\nWIDTH 1\nPOINTS 1\nDATA ascii\n", "SIZE has 2 entries but FIELDS has 3"},
      {"FIELDS x y z\nSIZE 4 4 4\nTYPE F F Q\nWIDTH 1\nPOINTS 1\nDATA ascii\n", "TYPE must be I, U or F, got 'Q'"},
      {"FIELDS x y z\nSIZE 4 4 2\nTYPE F F F\nWIDTH 1\nPOINTS 1\nDATA ascii\n", "TYPE F with SIZE 2"},
      {"FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 0 1\nWIDTH 1\nPOINTS 1\nDATA ascii\n", "COUNT 0 of field 'y'"},
      {"FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 2\nHEIGHT 2\nPOINTS 3\nDATA ascii\n", "does not equal POINTS 3"},
      {"FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nPOINTS -1\nDATA ascii\n", "non-negative integer for POINTS"},
      {"FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nDATA ascii\n", "no POINTS line"},
      {"FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nPOINTS 1\nFOO 1\nDATA ascii\n", "unknown PCD header keyword 'FOO'"},
      // Without DATA the first point line is read as a header line.
      {"FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nPOINTS 1\n", "unknown PCD header keyword '1'"},
  };
  int i = 0;
  for (const auto& c : cases) {
    const auto file = dir / ("h" + std::to_string(i++) + ".pcd");
    writeBytes(file, std::string(c.header) + "1 2 3\n");
    SCOPED_TRACE(c.header);
    expectReadError(file, c.problem);
  }
}

TEST(BadPcd, AsciiFewerLinesThanPoints) {
  const auto file = test::freshTempDir("bad_pcd_short") / "short.pcd";
  writeBytes(file, "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 3\nPOINTS 3\nDATA ascii\n1 2 3\n4 5 6\n");
  expectReadError(file, "ASCII data ends after 2 of POINTS 3 points");
}

TEST(BadPcd, CompressedSizeWordsThatLie) {
  const auto dir = test::freshTempDir("bad_pcd_compressed");
  const auto good = dir / "good.pcd";
  io::CloudWriteOptions options;
  options.pcd_encoding = io::PcdEncoding::BinaryCompressed;
  io::writePointCloud(good, test::clouds::syntheticCloud(100), options);
  const std::string bytes = readBytes(good);
  const std::size_t data = bytes.find("DATA binary_compressed\n") + std::string("DATA binary_compressed\n").size();

  std::string lying = bytes;
  lying[data + 3] = 0x7f;  // compressed size ~2 GB
  writeBytes(dir / "big_compressed.pcd", lying);
  expectReadError(dir / "big_compressed.pcd", "is larger than the", "byte");

  lying = bytes;
  lying[data + 4] ^= 0x01;  // uncompressed size off by one
  writeBytes(dir / "wrong_uncompressed.pcd", lying);
  expectReadError(dir / "wrong_uncompressed.pcd", "does not match POINTS 100", "byte");

  // PCL pads the file to whole pages: cut inside the compressed stream itself.
  const auto compressed = static_cast<unsigned char>(bytes[data]) | static_cast<unsigned char>(bytes[data + 1]) << 8;
  writeBytes(dir / "cut.pcd", bytes.substr(0, data + 8 + compressed - 5));
  expectReadError(dir / "cut.pcd", "bytes left (file truncated?)", "byte");
}

TEST(BadPcd, BinaryGarbageAndEmptyFile) {
  const auto dir = test::freshTempDir("bad_pcd_garbage");
  std::string garbage(4096, '\0');
  for (std::size_t i = 0; i < garbage.size(); ++i) garbage[i] = static_cast<char>((i * 7919u) & 0xff);
  writeBytes(dir / "garbage.pcd", garbage);
  expectReadError(dir / "garbage.pcd", "unknown PCD header keyword", "line 1");
  writeBytes(dir / "empty.pcd", "");
  expectReadError(dir / "empty.pcd", "no DATA line");
}

TEST(BadPly, VertexCountTooLarge) {
  expectReadError(crafted("vertex_count_too_large.ply"), "element vertex count 4000000000 needs at least 48000000000 bytes",
                  "byte");
}

TEST(BadPly, HeaderAndAsciiProblems) {
  const auto dir = test::freshTempDir("bad_ply");
  const std::string props = "property float x\nproperty float y\nproperty float z\n";
  struct Case {
    std::string content;
    const char* problem;
  } cases[] = {
      {"PLY\n", "the first line must be 'ply'"},
      {"ply\nformat ascii 1.0\nelement vertex 1\n" + props, "no end_header"},
      {"ply\nformat binary_middle_endian 1.0\nend_header\n", "unknown PLY format 'binary_middle_endian'"},
      {"ply\nformat ascii 1.0\nelement vertex 1\nproperty quad x\nend_header\n", "unknown PLY property type 'quad'"},
      {"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nend_header\n0 1\n",
       "no 'z' property"},
      {"ply\nformat ascii 1.0\nelement vertex 2\n" + props + "end_header\n1 2 3\n4 5\n", "too few values"},
      {"ply\nformat ascii 1.0\nelement vertex 2\n" + props + "end_header\n1 2 3 4\n4 5 6\n", "expected 3 values"},
      {"ply\nformat ascii 1.0\nelement vertex 3\n" + props + "end_header\n1 2 3\n4 5 6\n", "ends after 2 of 3 'vertex'"},
      {"ply\nformat ascii 1.0\nelement vertex 1\n" + props + "end_header\n1 two 3\n", "expected a number for property 'y'"},
      // A grid (obj_info columns x rows) other than the vertex count: a corrupt header (PCL overran
      // its buffer on it, found by fuzz_ply).
      {"ply\nformat ascii 1.0\nobj_info num_cols 1\nobj_info num_rows 1\nelement vertex 2\n" + props + "end_header\n1 2 3\n4 5 6\n",
       "obj_info num_cols 1 x num_rows 1 does not match the 2 vertices"},
      {"ply\nformat ascii 1.0\nobj_info num_rows 0\nelement vertex 2\n" + props + "end_header\n1 2 3\n4 5 6\n",
       "does not match the 2 vertices"},
      // An indented header line (PCL's reader aborted on an indented obj_info line, fuzz_ply).
      {"ply\nformat ascii 1.0\n obj_info echo 1\nelement vertex 1\n" + props + "end_header\n1 2 3\n",
       "header line starts with whitespace"},
  };
  int i = 0;
  for (const auto& c : cases) {
    const auto file = dir / ("p" + std::to_string(i++) + ".ply");
    writeBytes(file, c.content);
    SCOPED_TRACE(c.content);
    expectReadError(file, c.problem);
  }
}

// An organized scan (Cyberware obj_info columns x rows equal to the vertex count) is read.
TEST(BadPly, ObjInfoColumnsTimesRowsMatchingTheVerticesIsRead) {
  const auto dir = test::freshTempDir("ply_obj_info");
  writeBytes(dir / "grid.ply", "ply\nformat ascii 1.0\nobj_info num_cols 2\nobj_info num_rows 2\nelement vertex 4\n"
                               "property float x\nproperty float y\nproperty float z\nend_header\n"
                               "0 0 1\n1 0 1\n0 1 1\n1 1 1\n");
  EXPECT_EQ(io::readPointCloud(dir / "grid.ply").size(), 4u);
}

TEST(BadPly, TruncatedBinary) {
  const auto dir = test::freshTempDir("bad_ply_truncated");
  io::writePointCloud(dir / "good.ply", test::clouds::syntheticCloud(50));
  const std::string bytes = readBytes(dir / "good.ply");
  writeBytes(dir / "cut.ply", bytes.substr(0, bytes.size() - 5));
  expectReadError(dir / "cut.ply", "count too large or file truncated", "byte");
}

TEST(BadLas, BadSignature) {
  expectReadError(crafted("bad_signature.las"), "bad signature 'LASX', expected 'LASF'", "byte 0");
}

TEST(BadLas, PointCountOfTenToTheTwelve) {
  expectReadError(crafted("huge_count.las"), "of 1000000000000: point count (header byte 247)", "byte");
  expectReadError(crafted("huge_count.las"), "count too large or file truncated");
}

TEST(BadLas, TruncatedMidRecord) {
  // Records start at 227 and are 28 bytes: record 3 starts at byte 283 and is cut 10 bytes short.
  expectReadError(crafted("truncated_mid_record.las"), "the file ends inside or before point record 3 of 3",
                  "byte 283");
}

TEST(BadLas, HeaderFieldsOutOfRange) {
  const auto dir = test::freshTempDir("bad_las_fields");
  const std::string good = readBytes(crafted("three_points_1_2_format1.las"));
  struct Patch {
    std::size_t at;
    std::string bytes;
    const char* problem;
    const char* location;
  } patches[] = {
      {25, std::string(1, '\x07'), "unsupported LAS version 1.7", "byte 24"},
      {94, std::string("\x10\x00", 2), "header size 16 is invalid for LAS 1.2", "byte 94"},
      {96, std::string("\x00\x10\x00\x00", 4), "offset to point data 4096 is outside the file", "byte 96"},
      {104, std::string(1, '\x81'), "marks LAZ-compressed points, but the LASzip VLR", "byte 104"},
      {104, std::string(1, '\x05'), "point format 5 carries waveforms", "byte 104"},
      {104, std::string(1, '\x06'), "point format 6 needs LAS 1.4 (not 1.2)", "byte 104"},
      {105, std::string("\x14\x00", 2), "point record length 20 is smaller than the 28 bytes of point format 1", "byte 105"},
      {131, std::string(8, '\0'), "scale factor 0.000000 is zero or not finite", "byte 131"},
      {100, std::string("\xff\xff\x00\x00", 4), "65535 VLRs cannot fit", "byte 100"},
  };
  int i = 0;
  for (const auto& p : patches) {
    std::string bytes = good;
    bytes.replace(p.at, p.bytes.size(), p.bytes);
    const auto file = dir / ("f" + std::to_string(i++) + ".las");
    writeBytes(file, bytes);
    SCOPED_TRACE(p.problem);
    expectReadError(file, p.problem, p.location);
  }
  writeBytes(dir / "short.las", good.substr(0, 100));
  expectReadError(dir / "short.las", "fewer than the 227-byte LAS header");
  writeBytes(dir / "empty.las", "");
  expectReadError(dir / "empty.las", "bad signature ''");
}

TEST(BadLas, Las14CountsThatDisagree) {
  const auto dir = test::freshTempDir("bad_las_counts");
  io::CloudWriteOptions options;
  options.las_version_minor = 4;
  options.las_point_format = 1;  // legacy format: both counts are written
  io::writePointCloud(dir / "good.las", test::clouds::syntheticCloud(5), options);
  std::string bytes = readBytes(dir / "good.las");
  bytes[247] = 6;
  writeBytes(dir / "disagree.las", bytes);
  expectReadError(dir / "disagree.las", "64-bit point count 6 disagrees with the legacy count 5", "byte 247");
}

TEST(BadKittiBin, SizeNotAMultipleOf16) {
  const auto file = crafted("not_multiple_of_16.bin");
  expectReadError(file, "truncated record: the file size 55 is not a multiple of 16 bytes", "byte 48");
  expectCloudError([&] { io::readKittiBin(file, io::KittiBinLayout::Xyz); }, file, "not a multiple of 12 bytes", "byte 48");
}

TEST(BadInput, LazWithUncompressedPointsIsRefusedClearly) {
  const auto file = crafted("compressed.laz");  // uncompressed LAS records behind a .laz name
  const std::string problem =
      "the .laz file holds uncompressed LAS point data (no compression bit in the point format byte); rename it to .las";
  try {
    io::readPointCloud(file);
    FAIL() << "a .laz file with uncompressed points was read";
  } catch (const io::IoError& e) {
    EXPECT_EQ(e.problem(), problem);
    EXPECT_EQ(e.file(), file.string());
  }
  expectCloudError([&] { io::describePointCloud(file); }, file, problem);
}

TEST(BadInput, MissingFileInEveryFormat) {
  const auto dir = test::freshTempDir("missing_cloud");
  for (const char* name : {"none.pcd", "none.ply", "none.las", "none.bin"}) {
    SCOPED_TRACE(name);
    expectReadError(dir / name, "file does not exist");
  }
  expectCloudError([&] { io::readLasHeader(dir / "none.las"); }, dir / "none.las", "file does not exist");
}

TEST(NonFinitePoints, AsciiPcdNanPointsAreDroppedAndCounted) {
  io::ReadReport report;
  const PointCloud cloud = io::readPointCloud(crafted("nan_points.pcd"), &report);
  ASSERT_EQ(cloud.size(), 4u);
  EXPECT_EQ(cloud.intensity, (std::vector<float>{10, 12, 14, 15}));
  EXPECT_EQ(cloud.points[3], Eigen::Vector3d(0.5, 0.25, 0.125));
  EXPECT_EQ(report.dropped_non_finite, 2u);
  ASSERT_EQ(report.warnings.size(), 1u);
  EXPECT_EQ(report.warnings[0], "dropped 2 points with NaN/Inf coordinates");
}

TEST(NonFinitePoints, DroppedFromBinaryPcdPlyAndKittiBin) {
  const auto dir = test::freshTempDir("non_finite");
  PointCloud cloud = test::clouds::syntheticCloud(20);
  cloud.rgb.clear();
  cloud.points[2].x() = std::numeric_limits<double>::quiet_NaN();
  cloud.points[7].z() = std::numeric_limits<double>::infinity();
  cloud.points[8].y() = -std::numeric_limits<double>::infinity();
  for (const char* name : {"n.pcd", "n_ascii.pcd", "n.ply", "n_ascii.ply", "n.bin"}) {
    SCOPED_TRACE(name);
    io::CloudWriteOptions options;
    options.pcd_encoding = std::string(name) == "n_ascii.pcd" ? io::PcdEncoding::Ascii : io::PcdEncoding::Binary;
    options.ply_binary = std::string(name) != "n_ascii.ply";
    io::writePointCloud(dir / name, cloud, options);
    io::ReadReport report;
    const PointCloud read = io::readPointCloud(dir / name, &report);
    EXPECT_EQ(read.size(), 17u);
    EXPECT_EQ(report.dropped_non_finite, 3u);
    EXPECT_EQ(report.warnings, (std::vector<std::string>{"dropped 3 points with NaN/Inf coordinates"}));
    EXPECT_EQ(read.intensity.size(), 17u);
    EXPECT_EQ(read.intensity[2], cloud.intensity[3]);  // fields stay aligned with their points
  }
}

}  // namespace
}  // namespace mapstation
