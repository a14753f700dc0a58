// Our PCD decoder (core/io/src/pcd_body.cpp), through the public reader: round trips through our
// writer, hand-written files with every TYPE/SIZE, COUNT > 1, padding fields and organised clouds
// in all three encodings, and corrupt LZF streams with correct size words.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#include "mapstation/io/point_cloud_io.hpp"
#include "point_cloud_test_helpers.hpp"
#include "test_data.hpp"

namespace mapstation {
namespace {

namespace fs = std::filesystem;
using geometry::PointCloud;
using io::PcdEncoding;
using test::clouds::expectCloudError;
using test::clouds::writeBytes;

// ---- building files ---------------------------------------------------------------------------

// Little-endian bytes of `v` (the test hosts are little-endian, as PCD files are in practice).
template <typename T>
void put(std::string& bytes, T v) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof v);
  bytes.append(b, sizeof b);
}

std::string u32(std::uint32_t v) {
  std::string s;
  put(s, v);
  return s;
}

// An LZF stream of literal runs only (at most 32 bytes each): valid, if not small.
std::string lzfLiterals(const std::string& raw) {
  std::string out;
  for (std::size_t i = 0; i < raw.size(); i += 32) {
    const std::string run = raw.substr(i, 32);
    out += static_cast<char>(run.size() - 1);
    out += run;
  }
  return out;
}

// `header` up to (without) the DATA line, then binary_compressed data: the size words and `stream`.
std::string compressedPcd(const std::string& header, std::size_t uncompressed, const std::string& stream) {
  return header + "DATA binary_compressed\n" + u32(static_cast<std::uint32_t>(stream.size())) +
         u32(static_cast<std::uint32_t>(uncompressed)) + stream;
}

fs::path written(const fs::path& dir, const std::string& name, const std::string& bytes) {
  writeBytes(dir / name, bytes);
  return dir / name;
}

// ---- round trips through our writer ----------------------------------------------------------

struct RoundTripCase {
  PcdEncoding encoding;
  bool double_coordinates, intensity, time;
};

class PcdDecoderRoundTrip : public ::testing::TestWithParam<RoundTripCase> {};

TEST_P(PcdDecoderRoundTrip, ReadsBackExactly) {
  const RoundTripCase c = GetParam();
  const auto file = test::freshTempDir("pcd_decoder_roundtrip") / "cloud.pcd";
  PointCloud cloud = test::clouds::syntheticCloud(1000, 3.0e5, 1.7e9);  // UTM-like: float64 matters
  cloud.rgb.clear();
  if (!c.intensity) cloud.intensity.clear();
  if (!c.time) cloud.time.clear();
  io::CloudWriteOptions options;
  options.pcd_encoding = c.encoding;
  options.pcd_ply_double_coordinates = c.double_coordinates;
  io::writePointCloud(file, cloud, options);

  io::ReadReport report;
  const PointCloud read = io::readPointCloud(file, &report);
  ASSERT_EQ(read.size(), cloud.size());
  EXPECT_EQ(report.dropped_non_finite, 0u);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      const double expected = c.double_coordinates ? cloud.points[i][k]
                                                   : static_cast<double>(static_cast<float>(cloud.points[i][k]));
      ASSERT_EQ(read.points[i][k], expected) << "point " << i << " axis " << k;
    }
  }
  EXPECT_EQ(read.intensity, cloud.intensity);
  EXPECT_EQ(read.time, cloud.time);
  EXPECT_TRUE(read.isConsistent());
}

std::vector<RoundTripCase> roundTripCases() {
  std::vector<RoundTripCase> cases;
  for (PcdEncoding e : {PcdEncoding::Ascii, PcdEncoding::Binary, PcdEncoding::BinaryCompressed}) {
    for (bool d : {false, true}) {
      for (bool i : {false, true}) {
        for (bool t : {false, true}) cases.push_back({e, d, i, t});
      }
    }
  }
  return cases;
}

std::string roundTripName(const ::testing::TestParamInfo<RoundTripCase>& info) {
  const char* encodings[] = {"ascii", "binary", "compressed"};
  const RoundTripCase& c = info.param;
  return std::string(encodings[static_cast<int>(c.encoding)]) + (c.double_coordinates ? "_f64" : "_f32") +
         (c.intensity ? "_intensity" : "") + (c.time ? "_time" : "");
}

INSTANTIATE_TEST_SUITE_P(EncodingsAndFields, PcdDecoderRoundTrip, ::testing::ValuesIn(roundTripCases()),
                         roundTripName);

// ---- hand-written files ----------------------------------------------------------------------

TEST(PcdDecoder, AsciiIntegerFieldsOfEverySize) {
  const auto dir = test::freshTempDir("pcd_decoder_ascii_int");
  const auto file = written(dir, "int.pcd",
                            "VERSION 0.7\nFIELDS x y z intensity time\nSIZE 1 2 4 1 8\nTYPE I U I U U\n"
                            "WIDTH 3\nHEIGHT 1\nPOINTS 3\nDATA ascii\n"
                            "-128 65535 -2147483648 255 18446744073709551615\n"
                            "127 0 2147483647 0 0\n"
                            "+5 +7 -9 +1 1234567890123\n");
  const PointCloud cloud = io::readPointCloud(file);
  ASSERT_EQ(cloud.size(), 3u);
  EXPECT_EQ(cloud.points[0], Eigen::Vector3d(-128, 65535, -2147483648.0));
  EXPECT_EQ(cloud.points[1], Eigen::Vector3d(127, 0, 2147483647.0));
  EXPECT_EQ(cloud.points[2], Eigen::Vector3d(5, 7, -9));
  EXPECT_EQ(cloud.intensity, (std::vector<float>{255, 0, 1}));
  EXPECT_EQ(cloud.time, (std::vector<double>{18446744073709551615.0, 0, 1234567890123.0}));

  const auto wide = written(dir, "wide.pcd",
                            "FIELDS x y z i t\nSIZE 2 4 8 2 8\nTYPE I U I I I\nWIDTH 2\nPOINTS 2\nDATA ascii\n"
                            "-32768 4294967295 -9223372036854775808 -3 -1\n"
                            "32767 1 9223372036854775807 3 1\n");
  const PointCloud w = io::readPointCloud(wide);
  ASSERT_EQ(w.size(), 2u);
  EXPECT_EQ(w.points[0], Eigen::Vector3d(-32768, 4294967295.0, -9223372036854775808.0));
  EXPECT_EQ(w.points[1], Eigen::Vector3d(32767, 1, 9223372036854775807.0));
  EXPECT_EQ(w.intensity, (std::vector<float>{-3, 3}));
  EXPECT_EQ(w.time, (std::vector<double>{-1, 1}));
}

TEST(PcdDecoder, AsciiIntegerOutsideItsTypeIsAnError) {
  const auto dir = test::freshTempDir("pcd_decoder_ascii_range");
  const std::string header = "FIELDS x y z\nSIZE 4 4 1\nTYPE F F U\nWIDTH 1\nPOINTS 1\nDATA ascii\n";
  expectCloudError([&] { io::readPointCloud(written(dir, "u1.pcd", header + "1 2 256\n")); }, dir / "u1.pcd",
                   "value out of range of TYPE U SIZE 1 for value 3 (field 'z'), got '256'", "line 7");
  expectCloudError([&] { io::readPointCloud(written(dir, "neg.pcd", header + "1 2 -1\n")); }, dir / "neg.pcd",
                   "value out of range of TYPE U SIZE 1", "line 7");
}

TEST(PcdDecoder, AsciiFloat32AndFloat64Values) {
  const auto dir = test::freshTempDir("pcd_decoder_ascii_float");
  const auto file = written(dir, "f.pcd",
                            "FIELDS x y z\nSIZE 4 8 4\nTYPE F F F\nWIDTH 5\nPOINTS 5\nDATA ascii\n"
                            "0.1 0.1 -2.5e3\n"
                            "\n"
                            "  1e-50\t1e300   3 \n"  // float32 underflow becomes 0; blank line skipped
                            "nan 1 2\n"
                            "1 NaN 2\n"
                            "1e39 1 2\n");  // beyond float32: +inf, so dropped like NaN
  io::ReadReport report;
  const PointCloud cloud = io::readPointCloud(file, &report);
  EXPECT_EQ(report.dropped_non_finite, 3u);
  ASSERT_EQ(cloud.size(), 2u);
  EXPECT_EQ(cloud.points[0], Eigen::Vector3d(static_cast<double>(0.1f), 0.1, -2500.0));
  EXPECT_EQ(cloud.points[1], Eigen::Vector3d(0.0, 1e300, 3.0));
}

TEST(PcdDecoder, FieldsWithCountAboveOneGiveTheirFirstValue) {
  const auto dir = test::freshTempDir("pcd_decoder_count");
  const std::string header = "FIELDS normal x y z intensity\nSIZE 4 4 4 4 2\nTYPE F F F F U\nCOUNT 3 2 1 1 2\n"
                             "WIDTH 2\nPOINTS 2\n";
  const auto ascii = written(dir, "a.pcd", header + "DATA ascii\n0.1 0.2 0.3 1 -1 2 3 7 8\n"
                                                    "0.4 0.5 0.6 4 -4 5 6 9 10\n");
  std::string raw;
  for (float p : {0.0f, 1.0f}) {
    for (float v : {0.1f, 0.2f, 0.3f}) put(raw, v);     // normal[3]
    put(raw, 1.0f + 3 * p), put(raw, -1.0f - 3 * p);    // x[2]
    put(raw, 2.0f + 3 * p), put(raw, 3.0f + 3 * p);     // y, z
    put(raw, std::uint16_t(7 + 2 * p)), put(raw, std::uint16_t(8 + 2 * p));  // intensity[2]
  }
  const auto binary = written(dir, "b.pcd", header + "DATA binary\n" + raw);
  for (const auto& file : {ascii, binary}) {
    SCOPED_TRACE(file.string());
    const PointCloud cloud = io::readPointCloud(file);
    ASSERT_EQ(cloud.size(), 2u);
    EXPECT_EQ(cloud.points[0], Eigen::Vector3d(1, 2, 3));
    EXPECT_EQ(cloud.points[1], Eigen::Vector3d(4, 5, 6));
    EXPECT_EQ(cloud.intensity, (std::vector<float>{7, 9}));
    EXPECT_FALSE(cloud.hasTime());
  }
}

TEST(PcdDecoder, PaddingFieldsTakeTheirBytesAndNothingElse) {
  const auto dir = test::freshTempDir("pcd_decoder_padding");
  const std::string header = "FIELDS x _ y z _ time\nSIZE 4 1 4 4 4 8\nTYPE F U F F F F\nCOUNT 1 3 1 1 1 1\n"
                             "WIDTH 2\nPOINTS 2\n";
  std::string raw;
  for (int p = 0; p < 2; ++p) {
    put(raw, float(1 + p));
    raw += std::string(3, '\xee');
    put(raw, float(10 + p)), put(raw, float(100 + p));
    put(raw, std::numeric_limits<float>::quiet_NaN());  // padding: a NaN here drops nothing
    put(raw, 0.5 * p);
  }
  const auto binary = written(dir, "b.pcd", header + "DATA binary\n" + raw);
  const auto ascii = written(dir, "a.pcd", header + "DATA ascii\n1 0 0 0 10 100 nan 0\n2 1 2 3 11 101 nan 0.5\n");
  for (const auto& file : {binary, ascii}) {
    SCOPED_TRACE(file.string());
    io::ReadReport report;
    const PointCloud cloud = io::readPointCloud(file, &report);
    EXPECT_EQ(report.dropped_non_finite, 0u);
    ASSERT_EQ(cloud.size(), 2u);
    EXPECT_EQ(cloud.points[0], Eigen::Vector3d(1, 10, 100));
    EXPECT_EQ(cloud.points[1], Eigen::Vector3d(2, 11, 101));
    EXPECT_EQ(cloud.time, (std::vector<double>{0, 0.5}));
    EXPECT_FALSE(cloud.hasIntensity());
    EXPECT_EQ(io::describePointCloud(file).fields, (std::vector<std::string>{"x", "_", "y", "z", "_", "time"}));
  }
}

// An organised cloud (HEIGHT > 1) is read row by row, as one list of WIDTH × HEIGHT points.
TEST(PcdDecoder, OrganisedCloudsInEveryEncoding) {
  const auto dir = test::freshTempDir("pcd_decoder_organised");
  const std::string header = "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 3\nHEIGHT 2\nPOINTS 6\n";
  std::string ascii_lines, rows, columns[3];
  for (int p = 0; p < 6; ++p) {
    const float v[3] = {float(p), float(10 * p), float(-p)};
    ascii_lines += std::to_string(p) + " " + std::to_string(10 * p) + " " + std::to_string(-p) + "\n";
    for (int k = 0; k < 3; ++k) put(rows, v[k]), put(columns[k], v[k]);
  }
  const std::string column_major = columns[0] + columns[1] + columns[2];
  const fs::path files[] = {written(dir, "a.pcd", header + "DATA ascii\n" + ascii_lines),
                            written(dir, "b.pcd", header + "DATA binary\n" + rows),
                            written(dir, "c.pcd", compressedPcd(header, column_major.size(), lzfLiterals(column_major)))};
  for (const auto& file : files) {
    SCOPED_TRACE(file.string());
    const PointCloud cloud = io::readPointCloud(file);
    ASSERT_EQ(cloud.size(), 6u);
    for (int p = 0; p < 6; ++p) EXPECT_EQ(cloud.points[p], Eigen::Vector3d(p, 10 * p, -p)) << p;
  }
}

// Binary and binary_compressed with I/U fields of every size, COUNT > 1 and padding; the
// compressed copy holds the same values column by column.
TEST(PcdDecoder, BinaryAndCompressedWithManyFieldTypes) {
  const auto dir = test::freshTempDir("pcd_decoder_types");
  const std::string header =
      "VERSION 0.7\nFIELDS rgb x _ y z ring reflectivity offset_time\nSIZE 4 2 1 8 1 2 1 4\n"
      "TYPE U I U F I U U U\nCOUNT 1 1 2 1 1 1 1 1\nWIDTH 4\nHEIGHT 1\nPOINTS 4\n";
  const int n = 4;
  std::string rows;
  std::string columns[8];
  for (int p = 0; p < n; ++p) {
    std::string f[8];
    put(f[0], std::uint32_t(0xff00ff));
    put(f[1], std::int16_t(-1000 * p));
    put(f[2], std::uint8_t(0xab)), put(f[2], std::uint8_t(0xcd));
    put(f[3], 0.25 * p);
    put(f[4], std::int8_t(-p));
    put(f[5], std::uint16_t(p));
    put(f[6], std::uint8_t(200 + p));
    put(f[7], std::uint32_t(4000000000u + p));
    for (int k = 0; k < 8; ++k) rows += f[k], columns[k] += f[k];
  }
  std::string column_major;
  for (const auto& c : columns) column_major += c;
  const fs::path binary = written(dir, "b.pcd", header + "DATA binary\n" + rows);
  const fs::path compressed = written(dir, "c.pcd", compressedPcd(header, column_major.size(), lzfLiterals(column_major)));
  for (const auto& file : {binary, compressed}) {
    SCOPED_TRACE(file.string());
    const PointCloud cloud = io::readPointCloud(file);
    ASSERT_EQ(cloud.size(), std::size_t(n));
    for (int p = 0; p < n; ++p) {
      EXPECT_EQ(cloud.points[p], Eigen::Vector3d(-1000 * p, 0.25 * p, -p)) << p;
      EXPECT_EQ(cloud.intensity[p], float(200 + p)) << p;
      EXPECT_EQ(cloud.time[p], 4000000000.0 + p) << p;
    }
  }
}

TEST(PcdDecoder, IntensityAndTimeNamesInOrderOfPreference) {
  const auto dir = test::freshTempDir("pcd_decoder_names");
  const auto file = written(dir, "n.pcd",
                            "FIELDS offset_time reflectivity t x y z i timestamp\nSIZE 4 4 4 4 4 4 4 4\n"
                            "TYPE F F F F F F F F\nWIDTH 1\nPOINTS 1\nDATA ascii\n1 2 3 4 5 6 7 8\n");
  const PointCloud cloud = io::readPointCloud(file);
  ASSERT_EQ(cloud.size(), 1u);
  EXPECT_EQ(cloud.points[0], Eigen::Vector3d(4, 5, 6));
  EXPECT_EQ(cloud.intensity, std::vector<float>{7});  // "i" before "reflectivity"
  EXPECT_EQ(cloud.time, std::vector<double>{3});      // "t" before "timestamp" and "offset_time"
}

TEST(PcdDecoder, MissingCoordinateFieldIsAnError) {
  const auto dir = test::freshTempDir("pcd_decoder_no_z");
  const std::string header = "FIELDS x y Z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nPOINTS 1\n";
  for (const std::string& data : {std::string("DATA ascii\n1 2 3\n"), "DATA binary\n" + std::string(12, '\0')}) {
    SCOPED_TRACE(data);
    expectCloudError([&] { io::readPointCloud(written(dir, "z.pcd", header + data)); }, dir / "z.pcd",
                     "the cloud has no x, y, z fields");
  }
}

// A compressed stream with an overlapping back-reference (LZF repeats a 4-byte pattern 8 times)
// and one with the extra length byte.
TEST(PcdDecoder, CompressedBackReferences) {
  const auto dir = test::freshTempDir("pcd_decoder_backref");
  const std::string header = "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 3\nPOINTS 3\n";
  std::string one;
  put(one, 1.0f);
  // 4 literal bytes, then 32 bytes from 4 back: length 32 = 7 + 23 + 2 (ctrl 0xe0, extra byte 23).
  const std::string stream = std::string(1, '\x03') + one + "\xe0\x17\x03";
  const PointCloud cloud = io::readPointCloud(written(dir, "r.pcd", compressedPcd(header, 36, stream)));
  ASSERT_EQ(cloud.size(), 3u);
  for (const auto& p : cloud.points) EXPECT_EQ(p, Eigen::Vector3d(1, 1, 1));

  // x: 1 2 3; y and z copy x from 12 and 24 bytes back (length 12 = 7 + 3 + 2).
  std::string xs;
  for (float v : {1.0f, 2.0f, 3.0f}) put(xs, v);
  const std::string copies = std::string(1, '\x0b') + xs + "\xe0\x03\x0b" + "\xe0\x03\x0b";
  const PointCloud same = io::readPointCloud(written(dir, "s.pcd", compressedPcd(header, 36, copies)));
  ASSERT_EQ(same.size(), 3u);
  for (int p = 0; p < 3; ++p) EXPECT_EQ(same.points[p], Eigen::Vector3d(p + 1, p + 1, p + 1));
}

// One point of x y z float32 (12 bytes uncompressed); the size words agree with the header, the
// LZF stream itself is wrong.
TEST(PcdDecoder, CorruptLzfStreamsAreErrors) {
  const auto dir = test::freshTempDir("pcd_decoder_bad_lzf");
  const std::string header = "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nPOINTS 1\n";
  const std::size_t stream_at = header.size() + std::string("DATA binary_compressed\n").size() + 8;
  const std::string twelve(12, '\x01'), eight(8, '\x01');
  struct Case {
    const char* name;
    std::string stream;
    const char* problem;
    std::size_t at;  // byte offset in the stream of the op at fault
  } cases[] = {
      {"backref_before_start", std::string("\x20\x00", 2) + twelve,
       "corrupt LZF data: a back-reference to 1 bytes back, before the start of the output (0 bytes so far)", 0},
      {"backref_far_before_start", "\x03" + std::string(4, 'a') + "\x5f\xff" + eight,
       "before the start of the output (4 bytes so far)", 5},
      {"literal_past_end", "\x0b" + std::string(5, 'a'),
       "a literal run of 12 bytes goes past the end of the compressed data (5 bytes left)", 0},
      {"backref_cut_off", "\x07" + eight + "\x40", "a back-reference is cut off at the end of the compressed data", 9},
      {"long_backref_cut_off", "\x07" + eight + "\xe0", "a back-reference is cut off", 9},
      {"literal_longer", "\x0b" + twelve + std::string("\x00", 1) + "a",
       "it decompresses to more than the declared 12 bytes", 13},
      {"backref_longer", "\x07" + eight + std::string("\x60\x00", 2), "more than the declared 12 bytes", 9},
      {"shorter", "\x07" + eight, "it decompresses to only 8 of the declared 12 bytes", 9},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    const fs::path file = written(dir, std::string(c.name) + ".pcd", compressedPcd(header, 12, c.stream));
    expectCloudError([&] { io::readPointCloud(file); }, file, c.problem, "byte " + std::to_string(stream_at + c.at));
  }
}

// What the fuzzer found with PCL's reader (tests/data/fuzz/pcd/): a field "z\0" is not "z".
TEST(PcdDecoder, FieldNameWithNulIsNotACoordinate) {
  const auto dir = test::freshTempDir("pcd_decoder_nul");
  const std::string header =
      std::string("FIELDS x y z") + '\0' + " intensity\nSIZE 4 4 4 4\nTYPE F F F F\nWIDTH 1\nPOINTS 1\n";
  const auto file = written(dir, "nul.pcd", header + "DATA binary\n" + std::string(16, '\0'));
  expectCloudError([&] { io::readPointCloud(file); }, file, "the cloud has no x, y, z fields");
}

}  // namespace
}  // namespace mapstation
