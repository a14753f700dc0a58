// Our LAZ decoder on the laz-perf and PDAL files of ../shared/data/laz (see its README.md):
// every record equal, byte for byte, to the record of its uncompressed LAS twin; and our own
// encoding of each twin decodes back to the same records.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <tuple>

#include "mapstation/io/laz.hpp"
#include "mapstation/io/point_cloud_io.hpp"
#include "test_data.hpp"

namespace mapstation {
namespace {

// Compares records one by one and reports the first difference (point, byte) instead of a
// useless megabyte diff.
void expectSameRecords(const io::LasRecords& a, const io::LasRecords& b, std::size_t compare_bytes = 0) {
  ASSERT_EQ(a.header.point_count, b.header.point_count);
  const std::size_t length = compare_bytes ? compare_bytes : a.header.record_length;
  if (!compare_bytes) {
    ASSERT_EQ(a.header.record_length, b.header.record_length);
  }
  for (std::uint64_t i = 0; i < a.header.point_count; ++i) {
    const auto* ra = a.records.data() + i * a.header.record_length;
    const auto* rb = b.records.data() + i * b.header.record_length;
    if (!std::equal(ra, ra + length, rb)) {
      std::size_t k = 0;
      while (ra[k] == rb[k]) ++k;
      FAIL() << "record " << i << " differs at byte " << k << ": " << int(ra[k]) << " vs " << int(rb[k]);
    }
  }
}

struct Twin {
  const char* laz;
  const char* las;
  int format;
};

class LazTwins : public ::testing::TestWithParam<Twin> {};

TEST_P(LazTwins, DecodesToTheLasTwinRecordByRecord) {
  MAPSTATION_SHARED_DATA_OR_SKIP(laz, std::string("laz/") + GetParam().laz);
  MAPSTATION_SHARED_DATA_OR_SKIP(las, std::string("laz/") + GetParam().las);
  const io::LasRecords decoded = io::readLazRecords(laz);
  const io::LasRecords twin = io::readLasRecords(las);
  EXPECT_EQ(decoded.header.point_format, GetParam().format);
  EXPECT_EQ(decoded.header.point_format, twin.header.point_format);
  expectSameRecords(decoded, twin);
  // The same on one thread, and the cloud through readPointCloud equals the twin's.
  io::LazReadOptions one;
  one.threads = 1;
  EXPECT_EQ(io::readLazRecords(laz, one).records, decoded.records);
  const geometry::PointCloud a = io::readPointCloud(laz), b = io::readPointCloud(las);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(a.points, b.points);
  EXPECT_EQ(a.intensity, b.intensity);
  EXPECT_EQ(a.time, b.time);
  EXPECT_EQ(a.rgb, b.rgb);
}

TEST_P(LazTwins, OurEncodingOfTheTwinDecodesToIt) {
  MAPSTATION_SHARED_DATA_OR_SKIP(las, std::string("laz/") + GetParam().las);
  const io::LasRecords twin = io::readLasRecords(las);
  const auto dir = test::freshTempDir(std::string("laz_twin_") + GetParam().laz);
  for (std::uint32_t chunk : {50000u, 1000u, 1u}) {
    io::LazWriteOptions options;
    options.chunk_size = chunk;
    if (chunk == 1 && twin.header.point_count > 20000) continue;
    const auto out = dir / ("ours_" + std::to_string(chunk) + ".laz");
    io::writeLazRecords(out, twin, options);
    const io::LasRecords back = io::readLazRecords(out);
    expectSameRecords(back, twin);
    EXPECT_EQ(back.vlrs.size(), twin.vlrs.size());
    const io::LazFileInfo info = io::describeLaz(out);
    EXPECT_EQ(info.chunk_size, chunk);
    EXPECT_EQ(info.chunk_count, (twin.header.point_count + chunk - 1) / chunk);
  }
}

INSTANTIATE_TEST_SUITE_P(
    SharedLaz, LazTwins,
    ::testing::Values(Twin{"point10.las.laz", "point10.las", 0}, Twin{"point-time.las.laz", "point-time.las", 1},
                      Twin{"point-color-time.las.laz", "point-color-time.las", 3},
                      Twin{"extrabytes.laz", "extrabytes.las", 3}, Twin{"1815.laz", "1815.las", 1},
                      Twin{"autzen_trim.laz", "autzen_trim.las", 3},
                      Twin{"no-points-1.3.laz", "no-points-1.3.las", 0}),
    [](const ::testing::TestParamInfo<Twin>& info) {
      std::string name = info.param.laz;
      for (char& c : name) {
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
      }
      return name;
    });

// A LAS 1.4 header over format 1 records: the same points as point-time.las.
TEST(LazRealData, PointTime14MatchesPointTime) {
  MAPSTATION_SHARED_DATA_OR_SKIP(laz, "laz/point-time-1.4.las.laz");
  MAPSTATION_SHARED_DATA_OR_SKIP(las, "laz/point-time.las");
  const io::LasRecords decoded = io::readLazRecords(laz);
  EXPECT_EQ(decoded.header.version_minor, 4);
  const geometry::PointCloud a = io::readLaz(laz), b = io::readLas(las);
  ASSERT_EQ(a.size(), b.size());
  ASSERT_EQ(a.size(), 1065u);
  EXPECT_EQ(a.points, b.points);
  EXPECT_EQ(a.intensity, b.intensity);
  EXPECT_EQ(a.time, b.time);
}

// LAS 1.4 layered chunks (point14 / rgb14 items, version 3) against an independent writer's twin.
TEST(LazRealData, CopcFormat7IsTheColouredTwinAsASet) {
  MAPSTATION_SHARED_DATA_OR_SKIP(laz, "laz/1.2-with-color.copc.laz");
  MAPSTATION_SHARED_DATA_OR_SKIP(las, "laz/1.2-with-color.las");
  const geometry::PointCloud a = io::readLaz(laz), b = io::readLas(las);
  ASSERT_EQ(a.size(), b.size());
  ASSERT_EQ(a.size(), 1065u);
  // The two files have their own scales and offsets: coordinates agree to far below a millimetre,
  // not to the last bit of the double.
  using Key = std::tuple<long long, long long, long long, float, long long, std::uint16_t, std::uint16_t, std::uint16_t>;
  auto keys = [](const geometry::PointCloud& c) {
    std::vector<Key> k;
    auto q = [](double v, double unit) { return std::llround(v / unit); };
    for (std::size_t i = 0; i < c.size(); ++i) {
      k.emplace_back(q(c.points[i].x(), 1e-4), q(c.points[i].y(), 1e-4), q(c.points[i].z(), 1e-4), c.intensity[i],
                     q(c.time[i], 1e-7), c.rgb[i][0], c.rgb[i][1], c.rgb[i][2]);
    }
    std::sort(k.begin(), k.end());
    return k;
  };
  EXPECT_EQ(keys(a), keys(b));
}

TEST(LazRealData, DescribeAutzen) {
  MAPSTATION_SHARED_DATA_OR_SKIP(laz, "laz/autzen_trim.laz");
  const io::LazFileInfo info = io::describeLaz(laz);
  EXPECT_EQ(info.compressor, 2);
  EXPECT_EQ(info.chunk_count, 3u);
  const io::CloudFileInfo cloud = io::describePointCloud(laz);
  EXPECT_EQ(cloud.format, io::CloudFormat::Laz);
  EXPECT_EQ(cloud.encoding, "LAZ 1.2 point format 3 (34 B/point), 3 chunks");
  EXPECT_EQ(cloud.point_count, 110000u);
}

}  // namespace
}  // namespace mapstation
