// LAS 1.4 layered LAZ (formats 6-8) as files: PDAL's COPC file against its LAS twin, chunks we
// encode decoded by laz-perf, and writeLaz / readLaz / writeLazRecords / readLazRecords of
// formats 6-8 with extra bytes. (The chunk codecs alone: laz_layered_chunk_test.cpp.)
#include <gtest/gtest.h>

#include <limits>

#include <algorithm>
#include <cstdlib>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <tuple>
#include <random>
#include <string>
#include <vector>

#include "laz_chunk_codec.hpp"
#include "lazperf_oracle.hpp"
#include "laz_layered_records.hpp"
#include "little_endian.hpp"
#include "mapstation/io/las.hpp"
#include "mapstation/io/laz.hpp"
#include "test_data.hpp"

namespace mapstation::io::detail::laz {
namespace {

Bytes readFile(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  return Bytes(std::istreambuf_iterator<char>(in), {});
}

// x, y, z (mm), intensity, GPS time, R, G, B, classification.
using PointKey = std::tuple<long long, long long, long long, int, double, int, int, int, int>;

// The points of a LAS file's records, with its header's scale and offset.
PointKey keyOf(const Bytes& file, const std::uint8_t* r, std::size_t gps_at, std::size_t rgb_at, int classification) {
  long long xyz[3];
  for (int k = 0; k < 3; ++k) {
    const double scale = loadLittleEndian<double>(file.data() + 131 + 8 * k);
    const double offset = loadLittleEndian<double>(file.data() + 155 + 8 * k);
    xyz[k] = std::llround((offset + scale * loadLittleEndian<std::int32_t>(r + 4 * k)) * 1000.0);
  }
  return {xyz[0], xyz[1], xyz[2], loadLittleEndian<std::uint16_t>(r + 12), loadLittleEndian<double>(r + gps_at),
          loadLittleEndian<std::uint16_t>(r + rgb_at), loadLittleEndian<std::uint16_t>(r + rgb_at + 2),
          loadLittleEndian<std::uint16_t>(r + rgb_at + 4), classification};
}

// The chunks of PDAL's COPC file (LASzip/laz-perf wrote them: format 7, variable-size chunks),
// found by walking them one after another from the start of the point data, decode to exactly
// the points of its LAS twin (format 3), as a set.
TEST(LazLayered, CopcChunksDecodeToTheirLasTwin) {
  MAPSTATION_SHARED_DATA_OR_SKIP(copc_path, "laz/1.2-with-color.copc.laz");
  MAPSTATION_SHARED_DATA_OR_SKIP(twin_path, "laz/1.2-with-color.las");
  const Bytes copc = readFile(copc_path), twin = readFile(twin_path);
  ASSERT_GT(copc.size(), 375u);
  ASSERT_EQ(copc[104] & 0x3F, 7);
  const std::size_t record = loadLittleEndian<std::uint16_t>(copc.data() + 105);
  ASSERT_EQ(record, 36u);
  const auto total = static_cast<std::size_t>(loadLittleEndian<std::uint64_t>(copc.data() + 247));
  const std::vector<Item> items = itemsFor(7, 0);

  // Each chunk: the raw first record, its point count, 10 layer sizes, the layers.
  std::size_t at = loadLittleEndian<std::uint32_t>(copc.data() + 96) + 8;  // after the chunk table offset
  std::vector<PointKey> decoded;
  std::size_t chunks = 0;
  while (decoded.size() < total) {
    ASSERT_LE(at + record + 44, copc.size());
    const std::size_t count = loadLittleEndian<std::uint32_t>(copc.data() + at + record);
    std::size_t bytes = record + 44;
    for (int l = 0; l < 10; ++l) bytes += loadLittleEndian<std::uint32_t>(copc.data() + at + record + 4 + 4 * l);
    ASSERT_LE(at + bytes, copc.size());
    ASSERT_LE(decoded.size() + count, total);
    Bytes out(count * record);
    ASSERT_NO_THROW(decodeChunkLayered(items, copc.data() + at, bytes, count, out.data())) << "chunk " << chunks;
    for (std::size_t i = 0; i < count; ++i) {
      const std::uint8_t* r = out.data() + i * record;
      decoded.push_back(keyOf(copc, r, 22, 30, r[16]));
    }
    at += bytes;
    ++chunks;
  }
  EXPECT_GT(chunks, 1u);
  RecordProperty("chunks", static_cast<int>(chunks));

  const std::size_t twin_record = loadLittleEndian<std::uint16_t>(twin.data() + 105);
  const std::size_t twin_at = loadLittleEndian<std::uint32_t>(twin.data() + 96);
  const std::size_t twin_count = loadLittleEndian<std::uint32_t>(twin.data() + 107);
  ASSERT_EQ(twin_count, total);
  ASSERT_LE(twin_at + twin_count * twin_record, twin.size());
  std::vector<PointKey> expected;
  for (std::size_t i = 0; i < twin_count; ++i) {
    const std::uint8_t* r = twin.data() + twin_at + i * twin_record;
    expected.push_back(keyOf(twin, r, 20, 28, r[15] & 0x1F));  // format 3
  }
  ASSERT_EQ(decoded.size(), expected.size());
  ASSERT_EQ(expected.size(), 1065u);
  std::sort(decoded.begin(), decoded.end());
  std::sort(expected.begin(), expected.end());
  std::size_t same = 0;
  for (std::size_t i = 0; i < expected.size(); ++i) same += decoded[i] == expected[i] ? 1 : 0;
  EXPECT_EQ(same, expected.size()) << "of " << expected.size() << " points";
}

// Oracle: laz-perf (the npm package, LASzip-compatible) decodes chunks we encoded to the same
// records. laz-perf is looked for as in lazperf_oracle.hpp (MAPSTATION_LAZPERF_DIR, else the
// cache folder scripts/test installs it in); missing, the test skips, or fails in CI.
TEST(LazLayered, LazPerfDecodesOurChunks) {
  MAPSTATION_LAZPERF_OR_SKIP(lazperf_dir);
  const std::string dir = lazperf_dir.string();
  const std::filesystem::path tmp = mapstation::test::freshTempDir("laz_layered_lazperf");
  Bytes input, expected;
  auto put32 = [&input](std::size_t v) {
    std::uint8_t b[4];
    storeLittleEndian<std::uint32_t>(b, static_cast<std::uint32_t>(v));
    input.insert(input.end(), b, b + 4);
  };
  int cases = 0;
  for (int format : {6, 7, 8}) {
    for (std::uint16_t extra : {0, 3}) {
      const auto items = itemsFor(format, extra);
      const std::size_t record = recordLength(items);
      for (int kind = 0; kind < 3; ++kind) {
        const std::size_t count = kind == 2 ? 300 : 4000;
        const Bytes records = kind == 2 ? randomRecords(record, count, 77 + format)
                                        : scannerRecords(format, extra, count, 31 + format + extra, kind == 0 ? 4 : 1);
        const std::string chunk = encodeChunkLayered(items, records.data(), count);
        put32(static_cast<std::size_t>(format));
        put32(record);
        put32(count);
        put32(chunk.size());
        input.insert(input.end(), chunk.begin(), chunk.end());
        expected.insert(expected.end(), records.begin(), records.end());
        ++cases;
      }
    }
  }
  {
    std::ofstream out(tmp / "chunks.bin", std::ios::binary);
    out.write(reinterpret_cast<const char*>(input.data()), static_cast<std::streamsize>(input.size()));
  }
  const std::string command = "node \"" MAPSTATION_LAZ_TOOLS_DIR "/lazperf_chunk_oracle.cjs\" \"" + std::string(dir) +
                              "\" \"" + (tmp / "chunks.bin").string() + "\" \"" + (tmp / "records.bin").string() + "\"";
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  const Bytes decoded = readFile(tmp / "records.bin");
  ASSERT_EQ(decoded.size(), expected.size());
  // Compare case by case so a failure names the format.
  std::size_t at = 0;
  for (int format : {6, 7, 8}) {
    for (std::uint16_t extra : {0, 3}) {
      const std::size_t record = recordLength(itemsFor(format, extra));
      for (int kind = 0; kind < 3; ++kind) {
        const std::size_t bytes = record * (kind == 2 ? 300 : 4000);
        const Bytes a(expected.begin() + long(at), expected.begin() + long(at + bytes));
        const Bytes b(decoded.begin() + long(at), decoded.begin() + long(at + bytes));
        EXPECT_EQ(firstDifference(a, b, record), -1) << "format " << format << " extra " << extra << " kind " << kind;
        at += bytes;
      }
    }
  }
  EXPECT_EQ(cases, 18);
}

// Through the public API: readLazRecords of the COPC file gives the twin's records as a set
// (x, y, z, intensity, GPS time, RGB, classification), its chunk table and all.
TEST(LazLayered, CopcThroughReadLazRecordsIsTheTwin) {
  MAPSTATION_SHARED_DATA_OR_SKIP(copc_path, "laz/1.2-with-color.copc.laz");
  MAPSTATION_SHARED_DATA_OR_SKIP(twin_path, "laz/1.2-with-color.las");
  const io::LasRecords copc = io::readLazRecords(copc_path);
  const io::LasRecords twin = io::readLasRecords(twin_path);
  ASSERT_EQ(copc.header.point_format, 7);
  ASSERT_EQ(copc.header.point_count, 1065u);
  ASSERT_EQ(twin.header.point_count, 1065u);
  auto keys = [](const io::LasRecords& f, std::size_t gps_at, std::size_t rgb_at, std::size_t class_at, int mask) {
    std::vector<PointKey> k;
    for (std::size_t i = 0; i < f.header.point_count; ++i) {
      const std::uint8_t* r = f.records.data() + i * f.header.record_length;
      long long xyz[3];
      for (int a = 0; a < 3; ++a) {
        xyz[a] = std::llround((f.header.offset[a] + f.header.scale[a] * loadLittleEndian<std::int32_t>(r + 4 * a)) * 1000.0);
      }
      k.emplace_back(xyz[0], xyz[1], xyz[2], loadLittleEndian<std::uint16_t>(r + 12), loadLittleEndian<double>(r + gps_at),
                     loadLittleEndian<std::uint16_t>(r + rgb_at), loadLittleEndian<std::uint16_t>(r + rgb_at + 2),
                     loadLittleEndian<std::uint16_t>(r + rgb_at + 4), r[class_at] & mask);
    }
    std::sort(k.begin(), k.end());
    return k;
  };
  EXPECT_EQ(keys(copc, 22, 30, 16, 0xFF), keys(twin, 20, 28, 15, 0x1F));
}

io::LasRecords layeredFile(int format, std::uint16_t extra, std::size_t count, std::uint64_t seed) {
  io::LasRecords f;
  f.header.version_minor = 4;
  f.header.point_format = format;
  f.header.record_length = static_cast<std::uint16_t>(recordLength(itemsFor(format, extra)));
  f.header.point_count = count;
  f.header.scale = Eigen::Vector3d::Constant(0.001);
  f.header.offset = Eigen::Vector3d(1000.0, 2000.0, 0.0);
  f.header.global_encoding = 1u << 4;
  f.records = scannerRecords(format, extra, count, seed);
  return f;
}

// readLaz with a LazFileInfo describes the file from the same read that decodes it.
TEST(LazLayered, ReadLazFillsTheDescriptionFromOneRead) {
  const std::filesystem::path dir = mapstation::test::freshTempDir("laz_layered_info");
  const io::LasRecords f = layeredFile(7, 0, 2500, 11);
  const std::filesystem::path file = dir / "info.laz";
  io::LazWriteOptions options;
  options.chunk_size = 1000;
  io::writeLazRecords(file, f, options);
  io::LazFileInfo info;
  const auto cloud = io::readLaz(file, info);
  const io::LazFileInfo described = io::describeLaz(file);
  EXPECT_EQ(info.compressor, described.compressor);
  EXPECT_EQ(info.version, described.version);
  EXPECT_EQ(info.chunk_size, described.chunk_size);
  EXPECT_EQ(info.chunk_count, 3u);
  EXPECT_EQ(info.items, described.items);
  EXPECT_EQ(cloud.points, io::readLaz(file).points);
}

// A non-finite gps_time names the chunk and its byte offset, like the chunks' other errors.
TEST(LazLayered, NonFiniteGpsTimeNamesItsChunk) {
  const std::filesystem::path dir = mapstation::test::freshTempDir("laz_layered_nan_time");
  io::LasRecords f = layeredFile(6, 0, 3000, 7);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  storeLittleEndian<double>(f.records.data() + 2500 * f.header.record_length + 22, nan);  // point 2501: chunk 3
  const std::filesystem::path file = dir / "nan_time.laz";
  io::LazWriteOptions options;
  options.chunk_size = 1000;
  io::writeLazRecords(file, f, options);
  try {
    io::readLaz(file);
    FAIL() << "a NaN gps_time was read";
  } catch (const io::IoError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("nan_time.laz"), std::string::npos) << what;
    EXPECT_NE(what.find("chunk 3 of 3 (byte "), std::string::npos) << what;
    EXPECT_NE(what.find("gps_time of point 2501"), std::string::npos) << what;
  }
}

// writeLazRecords / readLazRecords keep every byte of formats 6-8 with extra bytes, with one
// chunk or many.
TEST(LazLayered, WriteLazRecordsRoundTripIsExact) {
  const std::filesystem::path dir = mapstation::test::freshTempDir("laz_layered_records");
  for (int format : {6, 7, 8}) {
    for (std::uint16_t extra : {0, 4}) {
      const io::LasRecords f = layeredFile(format, extra, 12345, 50 + format + extra);
      for (std::uint32_t chunk : {1000u, 50000u}) {
        const std::filesystem::path file =
            dir / ("f" + std::to_string(format) + "_e" + std::to_string(extra) + "_c" + std::to_string(chunk) + ".laz");
        io::LazWriteOptions options;
        options.chunk_size = chunk;
        io::writeLazRecords(file, f, options);
        const io::LasRecords back = io::readLazRecords(file);
        EXPECT_EQ(back.header.point_format, format);
        EXPECT_EQ(back.header.record_length, f.header.record_length);
        ASSERT_EQ(back.header.point_count, f.header.point_count);
        EXPECT_EQ(firstDifference(f.records, back.records, f.header.record_length), -1)
            << "format " << format << " extra " << extra << " chunk " << chunk;
        const io::LazFileInfo info = io::describeLaz(file);
        EXPECT_EQ(info.compressor, 3);
        EXPECT_EQ(info.chunk_count, (f.header.point_count + chunk - 1) / chunk);
        EXPECT_LT(std::filesystem::file_size(file), f.records.size() / 2);
      }
    }
  }
}

// writeLaz / readLaz of a cloud in formats 6-8 give what writeLas / readLas give.
TEST(LazLayered, WriteLazCloudRoundTripMatchesLas) {
  const std::filesystem::path dir = mapstation::test::freshTempDir("laz_layered_cloud");
  std::mt19937_64 rng(5);
  geometry::PointCloud cloud;
  double t = 1.0e5;
  for (int i = 0; i < 20000; ++i) {
    cloud.points.emplace_back(100.0 + 0.01 * i + 0.001 * double(rng() % 100), -50.0 + 0.02 * double(rng() % 1000),
                              3.0 + 0.001 * double(rng() % 5000));
    cloud.intensity.push_back(static_cast<float>(rng() % 4000));
    t += (rng() % 10 == 0) ? 0.0 : 1.0e-5;
    cloud.time.push_back(t);
    cloud.rgb.push_back({static_cast<std::uint16_t>(rng()), static_cast<std::uint16_t>(rng() % 256),
                         static_cast<std::uint16_t>(40000 + rng() % 30)});
  }
  for (int format : {6, 7, 8}) {
    io::LazWriteOptions options;
    options.las.version_minor = 4;
    options.las.point_format = format;
    options.chunk_size = 7000;
    const auto laz = dir / ("cloud" + std::to_string(format) + ".laz");
    const auto las = dir / ("cloud" + std::to_string(format) + ".las");
    io::writeLaz(laz, cloud, options);
    io::writeLas(las, cloud, options.las);
    const geometry::PointCloud a = io::readLaz(laz), b = io::readLas(las);
    ASSERT_EQ(a.size(), cloud.size());
    ASSERT_EQ(b.size(), cloud.size());
    EXPECT_EQ(a.points, b.points) << "format " << format;
    EXPECT_EQ(a.intensity, b.intensity) << "format " << format;
    EXPECT_EQ(a.time, b.time) << "format " << format;
    EXPECT_EQ(a.time, cloud.time) << "format " << format;
    EXPECT_EQ(a.rgb, b.rgb) << "format " << format;
    if (format >= 7) {
      EXPECT_EQ(a.rgb, cloud.rgb) << "format " << format;
    }
  }
}

}  // namespace
}  // namespace mapstation::io::detail::laz
