// Our LAZ writer and reader together: raw records of every point format (with extra bytes)
// round-trip exactly, in one chunk or many; clouds through writeLaz / writePointCloud; empty
// files; and the chunk codec on extreme inputs.
#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "laz_chunk_codec.hpp"
#include "mapstation/io/laz.hpp"
#include "mapstation/io/point_cloud_io.hpp"
#include "point_cloud_test_helpers.hpp"
#include "test_data.hpp"

namespace mapstation {
namespace {

// Records like a spinning scanner's: slowly moving coordinates, a few returns per pulse, steady
// time steps, colour that changes now and then; and with `noise` every byte random.
io::LasRecords makeRecords(int format, std::size_t extra, std::size_t n, bool noise, unsigned seed = 3) {
  io::LasRecords r;
  r.header.version_minor = format >= 6 ? 4 : 2;
  r.header.point_format = format;
  r.header.record_length = static_cast<std::uint16_t>(io::lasStandardRecordLength(format) + extra);
  r.header.point_count = n;
  r.header.scale = Eigen::Vector3d::Constant(0.001);
  r.header.global_encoding = format >= 6 ? 16 : 0;
  r.records.resize(n * r.header.record_length);
  std::mt19937 rng(seed);
  const std::size_t length = r.header.record_length;
  double t = 1000.0;
  for (std::size_t i = 0; i < n; ++i) {
    std::uint8_t* p = r.records.data() + i * length;
    if (noise) {
      for (std::size_t k = 0; k < length; ++k) p[k] = static_cast<std::uint8_t>(rng());
      continue;
    }
    const double a = 0.001 * static_cast<double>(i);
    const auto x = static_cast<std::int32_t>(20000 * std::cos(a) + rng() % 50);
    const auto y = static_cast<std::int32_t>(20000 * std::sin(a) + rng() % 50);
    const auto z = static_cast<std::int32_t>(-1500 + rng() % 300);
    std::memcpy(p, &x, 4);
    std::memcpy(p + 4, &y, 4);
    std::memcpy(p + 8, &z, 4);
    const auto intensity = static_cast<std::uint16_t>(rng() % 4096);
    std::memcpy(p + 12, &intensity, 2);
    const unsigned returns = 1 + rng() % 3, ret = 1 + static_cast<unsigned>(i % returns);
    if (format >= 6) {
      p[14] = static_cast<std::uint8_t>(ret | (returns << 4));
      p[15] = static_cast<std::uint8_t>(rng() % 4);  // flags
      p[16] = static_cast<std::uint8_t>(rng() % 8 == 0 ? 6 : 2);
      p[17] = static_cast<std::uint8_t>(rng() % 3);
      const auto angle = static_cast<std::int16_t>(rng() % 2000 - 1000);
      std::memcpy(p + 18, &angle, 2);
      p[20] = static_cast<std::uint8_t>(i / 1000);  // user data
      const auto source = static_cast<std::uint16_t>(i / 5000);
      std::memcpy(p + 20, &source, 2);
    } else {
      p[14] = static_cast<std::uint8_t>(ret | (returns << 3) | ((i / 700) % 2 << 6));
      p[15] = static_cast<std::uint8_t>(rng() % 8 == 0 ? 6 : 2);
      p[16] = static_cast<std::uint8_t>(static_cast<std::int8_t>(rng() % 60 - 30));
      p[17] = static_cast<std::uint8_t>(i / 1000);
      const auto source = static_cast<std::uint16_t>(i / 5000);
      std::memcpy(p + 18, &source, 2);
    }
    if (ret == 1) t += 1e-5 * (rng() % 10 == 0 ? 3 : 1);
    const int time_at = format >= 6 ? 22 : 20;
    if (format == 1 || format == 3 || format >= 6) std::memcpy(p + time_at, &t, 8);
    const int rgb_at = format == 2 ? 20 : format == 3 ? 28 : 30;
    if (format == 2 || format == 3 || format == 7 || format == 8) {
      for (int c = 0; c < (format == 8 ? 4 : 3); ++c) {
        const auto v = static_cast<std::uint16_t>((i / 37) * 257 * (c + 1) + (rng() % 5 == 0 ? rng() % 256 : 0));
        std::memcpy(p + rgb_at + 2 * c, &v, 2);
      }
    }
    const std::size_t standard = io::lasStandardRecordLength(format);
    for (std::size_t k = 0; k < extra; ++k) p[standard + k] = static_cast<std::uint8_t>(k == 0 ? i : rng() % 4);
  }
  return r;
}

void expectExactRoundTrip(const io::LasRecords& in, std::uint32_t chunk, const std::string& name) {
  const auto dir = test::freshTempDir("laz_roundtrip_" + name);
  io::LazWriteOptions options;
  options.chunk_size = chunk;
  const auto file = dir / "out.laz";
  io::writeLazRecords(file, in, options);
  const io::LasRecords out = io::readLazRecords(file);
  EXPECT_EQ(out.header.point_format, in.header.point_format);
  EXPECT_EQ(out.header.record_length, in.header.record_length);
  EXPECT_EQ(out.header.point_count, in.header.point_count);
  EXPECT_TRUE(out.header.compressed);
  ASSERT_EQ(out.records.size(), in.records.size());
  for (std::size_t i = 0; i < in.header.point_count; ++i) {
    const std::size_t at = i * in.header.record_length;
    if (std::memcmp(out.records.data() + at, in.records.data() + at, in.header.record_length) != 0) {
      FAIL() << name << ": record " << i << " differs";
    }
  }
  io::LazReadOptions one;
  one.threads = 1;
  EXPECT_EQ(io::readLazRecords(file, one).records, in.records) << name;
}

class LazFormats : public ::testing::TestWithParam<int> {};

TEST_P(LazFormats, RawRecordsWithExtraBytesRoundTripExactly) {
  const int format = GetParam();
  for (std::size_t extra : {0u, 3u}) {
    for (bool noise : {false, true}) {
      const std::string name = "f" + std::to_string(format) + "_e" + std::to_string(extra) + (noise ? "_noise" : "");
      const io::LasRecords in = makeRecords(format, extra, 12345, noise);
      expectExactRoundTrip(in, 50000, name);
      expectExactRoundTrip(in, 1000, name + "_chunks");  // 13 chunks, the last one short
    }
  }
}

auto formatName = [](const ::testing::TestParamInfo<int>& info) { return "format" + std::to_string(info.param); };
INSTANTIATE_TEST_SUITE_P(Pointwise, LazFormats, ::testing::Values(0, 1, 2, 3), formatName);
INSTANTIATE_TEST_SUITE_P(Layered, LazFormats, ::testing::Values(6, 7, 8), formatName);

TEST(LazRoundTrip, ChunkSizesOneAndExact) {
  const io::LasRecords in = makeRecords(3, 2, 300, false);
  expectExactRoundTrip(in, 1, "chunk1");
  expectExactRoundTrip(in, 300, "chunk300");
  expectExactRoundTrip(in, 299, "chunk299");
  expectExactRoundTrip(makeRecords(1, 0, 1, false), 50000, "one_point");
  expectExactRoundTrip(makeRecords(0, 0, 2, true), 50000, "two_points");
}

TEST(LazRoundTrip, CloudThroughWritePointCloud) {
  const auto dir = test::freshTempDir("laz_cloud");
  const geometry::PointCloud cloud = test::clouds::syntheticCloud(7000);
  for (int format : {0, 1, 2, 3}) {
    io::CloudWriteOptions options;
    options.las_point_format = format;
    options.laz_chunk_size = 3000;
    const auto laz = dir / ("c" + std::to_string(format) + ".laz");
    const auto las = dir / ("c" + std::to_string(format) + ".las");
    io::writePointCloud(laz, cloud, options);
    io::writePointCloud(las, cloud, options);
    const geometry::PointCloud a = io::readPointCloud(laz), b = io::readPointCloud(las);
    EXPECT_EQ(a.points, b.points);
    EXPECT_EQ(a.intensity, b.intensity);
    EXPECT_EQ(a.time, b.time);
    EXPECT_EQ(a.rgb, b.rgb);
    // The same records as the LAS file, and a header that says the same.
    const io::LasRecords ra = io::readLazRecords(laz), rb = io::readLasRecords(las);
    EXPECT_EQ(ra.records, rb.records);
    EXPECT_EQ(ra.header.point_count, 7000u);
    EXPECT_EQ(ra.header.points_by_return[0], 7000u);
    EXPECT_EQ(ra.header.min, rb.header.min);
    EXPECT_EQ(ra.header.max, rb.header.max);
    const io::CloudFileInfo info = io::describePointCloud(laz);
    EXPECT_EQ(info.encoding, "LAZ 1.2 point format " + std::to_string(format) + " (" +
                                 std::to_string(io::lasStandardRecordLength(format)) + " B/point), 3 chunks");
    EXPECT_LT(std::filesystem::file_size(laz), std::filesystem::file_size(las));
  }
}

TEST(LazRoundTrip, EmptyCloud) {
  const auto dir = test::freshTempDir("laz_empty");
  io::writeLaz(dir / "empty.laz", geometry::PointCloud{});
  EXPECT_EQ(io::readLaz(dir / "empty.laz").size(), 0u);
  const io::CloudFileInfo info = io::describePointCloud(dir / "empty.laz");
  EXPECT_EQ(info.point_count, 0u);
  EXPECT_EQ(info.encoding, "LAZ 1.2 point format 1 (28 B/point), 0 chunks");
  io::LasRecords none = makeRecords(3, 4, 0, false);
  io::writeLazRecords(dir / "none.laz", none);
  EXPECT_TRUE(io::readLazRecords(dir / "none.laz").records.empty());
}

TEST(LazRoundTrip, BadOptionsAreRefused) {
  const auto dir = test::freshTempDir("laz_options");
  io::LazWriteOptions options;
  options.chunk_size = 0;
  test::clouds::expectCloudError([&] { io::writeLaz(dir / "a.laz", test::clouds::syntheticCloud(3), options); },
                                 dir / "a.laz", "LAZ chunk size must be");
  io::LasRecords r = makeRecords(1, 0, 10, false);
  r.records.pop_back();
  test::clouds::expectCloudError([&] { io::writeLazRecords(dir / "b.laz", r); }, dir / "b.laz", "record bytes for 10 points");
  EXPECT_TRUE(std::filesystem::is_empty(dir));
}

// Identical points compress to almost nothing: the reader's bound on points per compressed byte
// must leave room for them.
TEST(LazRoundTrip, IdenticalPointsStayWithinTheReadersBound) {
  io::LasRecords r = makeRecords(3, 0, 50000, false);
  for (std::size_t i = 1; i < 50000; ++i) std::memcpy(r.records.data() + i * 34, r.records.data(), 34);
  const std::string chunk = io::detail::laz::encodeChunkPointwise(
      {{io::detail::laz::ItemType::Point10, 20, 2}, {io::detail::laz::ItemType::GpsTime11, 8, 2}, {io::detail::laz::ItemType::Rgb12, 6, 2}},
      r.records.data(), 50000);
  RecordProperty("bytes_for_50000_identical_points", static_cast<int>(chunk.size()));
  EXPECT_LT(50000.0 / static_cast<double>(chunk.size()), 4096.0) << chunk.size() << " bytes";
  expectExactRoundTrip(r, 50000, "identical");
}

}  // namespace
}  // namespace mapstation

namespace mapstation {
namespace {

// 200,000 identical points: the records are hundreds of times the file size, so the reader
// takes its careful path (buffers growing with the decoded data) and must still be exact.
TEST(LazRoundTrip, HugelyCompressibleFileReadsThroughTheGrowingBuffers) {
  io::LasRecords r = makeRecords(0, 0, 200000, false);
  for (std::size_t i = 1; i < 200000; ++i) std::memcpy(r.records.data() + i * 20, r.records.data(), 20);
  expectExactRoundTrip(r, 50000, "identical_200k");
  const auto dir = test::freshTempDir("laz_identical_cloud");
  io::writeLazRecords(dir / "same.laz", r);
  EXPECT_LT(std::filesystem::file_size(dir / "same.laz") * 64, r.records.size());
  const geometry::PointCloud cloud = io::readLaz(dir / "same.laz");
  ASSERT_EQ(cloud.size(), 200000u);
  EXPECT_EQ(cloud.points.front(), cloud.points.back());
}

}  // namespace
}  // namespace mapstation
