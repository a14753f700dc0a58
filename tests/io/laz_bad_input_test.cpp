// Damaged LAZ files: cut short anywhere, a flipped byte in a chunk, an absurd chunk count, a
// wrong or missing LASzip VLR. Each is an IoError naming the file (and, for chunk data, the
// chunk, the point and the byte offset), never a crash or a silent wrong cloud.
#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "mapstation/io/laz.hpp"
#include "mapstation/io/point_cloud_io.hpp"
#include "point_cloud_test_helpers.hpp"
#include "test_data.hpp"

namespace mapstation {
namespace {

using test::clouds::expectCloudError;
using test::clouds::readBytes;
using test::clouds::writeBytes;

struct Good {
  std::filesystem::path file;
  std::string bytes;
  std::uint32_t offset_to_points = 0;
  std::uint64_t table_at = 0;
  std::uint64_t laszip_vlr_data = 0;  // where the LASzip VLR's data starts
};

// 3,500 points of format 3 in chunks of 1,000: four chunks, the last one short.
Good goodFile(const std::filesystem::path& dir) {
  Good g;
  g.file = dir / "good.laz";
  io::LazWriteOptions options;
  options.las.point_format = 3;
  options.chunk_size = 1000;
  io::writeLaz(g.file, test::clouds::syntheticCloud(3500, 50.0, 0.0, 11), options);
  g.bytes = readBytes(g.file);
  std::memcpy(&g.offset_to_points, g.bytes.data() + 96, 4);
  std::int64_t table = 0;
  std::memcpy(&table, g.bytes.data() + g.offset_to_points, 8);
  g.table_at = static_cast<std::uint64_t>(table);
  g.laszip_vlr_data = g.offset_to_points - (34 + 6 * 3);
  return g;
}

std::filesystem::path variant(const Good& g, const std::string& name, const std::string& bytes) {
  const auto file = g.file.parent_path() / (name + ".laz");
  writeBytes(file, bytes);
  return file;
}

TEST(BadLaz, GoodFileReads) {
  const Good g = goodFile(test::freshTempDir("bad_laz_good"));
  EXPECT_EQ(io::readLaz(g.file).size(), 3500u);
  EXPECT_EQ(io::describeLaz(g.file).chunk_count, 4u);
}

TEST(BadLaz, TruncatedAnywhere) {
  const Good g = goodFile(test::freshTempDir("bad_laz_truncated"));
  // Inside the header, the VLRs, the chunk table pointer.
  expectCloudError([&] { io::readLaz(variant(g, "t100", g.bytes.substr(0, 100))); }, g.file.parent_path() / "t100.laz",
                   "fewer than the 227-byte LAS header");
  expectCloudError([&] { io::readLaz(variant(g, "tvlr", g.bytes.substr(0, g.offset_to_points - 10))); },
                   g.file.parent_path() / "tvlr.laz", "offset to point data");
  expectCloudError([&] { io::readLaz(variant(g, "tptr", g.bytes.substr(0, g.offset_to_points + 4))); },
                   g.file.parent_path() / "tptr.laz", "chunk count (3500 points in chunks of 1000) 4 needs 136 bytes but only 4");
  // Inside chunks 1, 2 and 4 (no chunk table then: the chunks are read in order until the data
  // runs out).
  const std::size_t chunk_bytes = static_cast<std::size_t>(g.table_at - g.offset_to_points - 8);
  for (const auto& [fraction, chunk] : std::vector<std::pair<double, std::string>>{{0.1, "chunk 1 of 4"}, {0.4, "chunk 2 of 4"}, {0.95, "chunk 4 of 4"}}) {
    const auto cut = g.offset_to_points + 8 + static_cast<std::size_t>(fraction * static_cast<double>(chunk_bytes));
    const auto file = variant(g, "tchunk" + std::to_string(cut), g.bytes.substr(0, cut));
    SCOPED_TRACE(chunk);
    expectCloudError([&] { io::readLaz(file); }, file, chunk);
    expectCloudError([&] { io::readLazRecords(file); }, file, "compressed data ends early");
    expectCloudError([&] { io::describePointCloud(file); }, file, chunk);
  }
  // Inside the chunk table.
  const auto file = variant(g, "ttable", g.bytes.substr(0, g.bytes.size() - 2));
  expectCloudError([&] { io::readLaz(file); }, file, "the chunk table is cut off");
}

TEST(BadLaz, FlippedByteInAChunk) {
  const Good g = goodFile(test::freshTempDir("bad_laz_flipped"));
  const std::size_t chunk_bytes = static_cast<std::size_t>(g.table_at - g.offset_to_points - 8);
  int reported = 0;
  for (double fraction : {0.3, 0.45, 0.6}) {
    std::string bytes = g.bytes;
    const auto at = g.offset_to_points + 8 + static_cast<std::size_t>(fraction * static_cast<double>(chunk_bytes));
    bytes[at] = static_cast<char>(bytes[at] ^ 0x5A);
    const auto file = variant(g, "flip" + std::to_string(at), bytes);
    try {
      io::readLazRecords(file);
      ADD_FAILURE() << "a flipped byte at " << at << " went unnoticed";
    } catch (const io::IoError& e) {
      EXPECT_EQ(e.file(), file.string());
      EXPECT_NE(std::string(e.what()).find("chunk "), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(": point "), std::string::npos) << e.what();
      ++reported;
    }
  }
  EXPECT_EQ(reported, 3);
}

TEST(BadLaz, AbsurdChunkTable) {
  const Good g = goodFile(test::freshTempDir("bad_laz_table"));
  std::string bytes = g.bytes;
  const std::uint32_t huge = 0xFFFFFFF0u;
  std::memcpy(&bytes[g.table_at + 4], &huge, 4);
  auto file = variant(g, "count", bytes);
  expectCloudError([&] { io::readLaz(file); }, file, "chunk count (chunk table at byte " + std::to_string(g.table_at) + ") 4294967280");
  bytes = g.bytes;
  const std::uint32_t one = 1;
  std::memcpy(&bytes[g.table_at + 4], &one, 4);
  file = variant(g, "few", bytes);
  expectCloudError([&] { io::readLaz(file); }, file, "1 chunks hold 1000 points, the header says 3500");
  bytes = g.bytes;
  bytes[g.table_at] = 2;
  file = variant(g, "version", bytes);
  expectCloudError([&] { io::readLaz(file); }, file, "chunk table version 2");
  // A header that claims many more points than the chunks hold.
  bytes = g.bytes;
  const std::uint32_t points = 4000000000u;
  std::memcpy(&bytes[107], &points, 4);
  file = variant(g, "points", bytes);
  expectCloudError([&] { io::readLaz(file); }, file, "chunk table");
}

TEST(BadLaz, ChunkTablePointerLost) {
  const Good g = goodFile(test::freshTempDir("bad_laz_pointer"));
  std::string bytes = g.bytes;
  const std::int64_t minus_one = -1;
  std::memcpy(&bytes[g.offset_to_points], &minus_one, 8);
  // -1: the last 8 bytes of the file are looked at (here: not a pointer), then chunks are read
  // in order, with a warning.
  auto file = variant(g, "minus1", bytes);
  io::ReadReport report;
  EXPECT_EQ(io::readLaz(file, &report).size(), 3500u);
  ASSERT_EQ(report.warnings.size(), 1u);
  EXPECT_NE(report.warnings[0].find("no chunk table"), std::string::npos);
  EXPECT_EQ(io::readLazRecords(file).records, io::readLazRecords(g.file).records);
  // With the pointer appended, as streaming writers do.
  std::string with_tail = bytes;
  const auto table = static_cast<std::int64_t>(g.table_at);
  with_tail.append(reinterpret_cast<const char*>(&table), 8);
  file = variant(g, "tail", with_tail);
  report = {};
  EXPECT_EQ(io::readLaz(file, &report).size(), 3500u);
  EXPECT_TRUE(report.warnings.empty());
}

TEST(BadLaz, WrongLaszipVlr) {
  const Good g = goodFile(test::freshTempDir("bad_laz_vlr"));
  const std::uint64_t vlr = g.laszip_vlr_data, vlr_header = vlr - 54;
  auto patched = [&](std::uint64_t at, const std::string& with) {
    std::string bytes = g.bytes;
    bytes.replace(at, with.size(), with);
    return bytes;
  };
  struct Case {
    const char* name;
    std::string bytes;
    const char* problem;
  } cases[] = {
      {"userid", patched(vlr_header + 2, "laszip encodeX"), "the LASzip VLR (user id \"laszip encoded\", record 22204) is missing"},
      {"compressor", patched(vlr, std::string("\x09\x00", 2)), "unknown compressor 9"},
      {"compressor1", patched(vlr, std::string("\x01\x00", 2)), "compressor 1 (pointwise, unchunked"},
      {"layered", patched(vlr, std::string("\x03\x00", 2)), "does not belong to compressor 3"},
      {"coder", patched(vlr + 2, std::string("\x01\x00", 2)), "unknown coder 1"},
      {"chunk0", patched(vlr + 12, std::string(4, '\0')), "chunk size 0"},
      {"itemcount", patched(vlr + 32, std::string("\x05\x00", 2)), "5 items need 64 bytes, the VLR has 52"},
      {"itemtype", patched(vlr + 34 + 6, std::string("\x63\x00", 2)), "item 2 has unknown type 99"},
      {"itemversion", patched(vlr + 34 + 4, std::string("\x09\x00", 2)), "item point10 version 9 is not supported"},
      {"itemsize", patched(vlr + 34 + 6 + 2, std::string("\x09\x00", 2)), "the items cover 35 bytes, the header's record length is 34"},
      {"firstitem", patched(vlr + 34, std::string("\x07\x00", 2)), "the first item is gpstime11"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const auto file = variant(g, c.name, c.bytes);
    expectCloudError([&] { io::readLaz(file); }, file, c.problem, "byte");
  }
}

TEST(BadLaz, UncompressedFormatByteOnALazFile) {
  const Good g = goodFile(test::freshTempDir("bad_laz_flag"));
  std::string bytes = g.bytes;
  bytes[104] = 3;
  const auto file = variant(g, "flag", bytes);
  // Read as LAS, the compressed bytes are too few for 3,500 uncompressed records.
  expectCloudError([&] { io::readLaz(file); }, file, "the file ends inside or before point record 2017 of 3500");
  expectCloudError([&] { io::readPointCloud(file); }, file, "the file ends inside or before point record 2017 of 3500");
}

}  // namespace
}  // namespace mapstation

namespace mapstation {
namespace {

// Random damage (flipped bytes anywhere, random cuts): every outcome is a cloud or an IoError.
TEST(BadLaz, RandomDamageIsAnIoErrorOrACloud) {
  const Good g = goodFile(test::freshTempDir("bad_laz_random"));
  std::mt19937 rng(17);
  int rejected = 0, read = 0;
  for (int trial = 0; trial < 300; ++trial) {
    std::string bytes = g.bytes;
    if (trial % 3 == 0) {
      bytes.resize(rng() % bytes.size());
    } else {
      for (int k = 0; k < 1 + trial % 4; ++k) bytes[rng() % bytes.size()] = static_cast<char>(rng());
    }
    const auto file = variant(g, "random", bytes);
    try {
      io::LazReadOptions options;
      options.threads = 1 + trial % 2;
      (void)io::readLazRecords(file, options);
      (void)io::readLaz(file, nullptr, options);
      ++read;
    } catch (const io::IoError& e) {
      EXPECT_EQ(e.file(), file.string());
      ++rejected;
    }
  }
  EXPECT_GT(rejected, 100);
  RecordProperty("read", read);
}

}  // namespace
}  // namespace mapstation
