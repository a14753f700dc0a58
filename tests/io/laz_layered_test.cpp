// The LAS 1.4 layered LAZ items (core/io/src/laz_layered.cpp, laz_point14.cpp, laz_rgb14.cpp,
// laz_byte14.cpp): chunks of formats 6, 7 and 8 with extra bytes round-trip to the byte, both
// for random records and for records shaped like a multi-channel scanner's; layers whose values
// never change are left out; damaged chunks give a ChunkError naming a sensible point.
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
#include "little_endian.hpp"
#include "mapstation/io/las.hpp"
#include "mapstation/io/laz.hpp"
#include "test_data.hpp"

namespace mapstation::io::detail::laz {
namespace {

using Bytes = std::vector<std::uint8_t>;

// The items of a record of LAS point format 6, 7 or 8 with `extra` extra bytes.
std::vector<Item> itemsFor(int format, std::uint16_t extra) {
  std::vector<Item> items{{ItemType::Point14, 30, 3}};
  if (format == 7) items.push_back({ItemType::Rgb14, 6, 3});
  if (format == 8) items.push_back({ItemType::RgbNir14, 8, 3});
  if (extra > 0) items.push_back({ItemType::Byte14, extra, 3});
  return items;
}

std::size_t recordLength(const std::vector<Item>& items) {
  std::size_t n = 0;
  for (const Item& i : items) n += i.size;
  return n;
}

Bytes randomRecords(std::size_t record, std::size_t count, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  Bytes out(record * count);
  for (auto& b : out) b = static_cast<std::uint8_t>(rng());
  return out;
}

// Records like a scanner's: up to four channels taking turns in bursts, pulses of 1-5 returns
// sharing one GPS time, regular time steps with occasional jumps (and returns to an older
// time sequence), slowly moving coordinates, scan angle and colour, a mostly constant class.
Bytes scannerRecords(int format, std::uint16_t extra, std::size_t count, std::uint64_t seed, int channels = 4) {
  std::mt19937_64 rng(seed);
  const std::size_t record = recordLength(itemsFor(format, extra));
  Bytes out(record * count, 0);
  std::int32_t x = 1000000, y = -2000000, z = 5000;
  double t = 250000.0 + double(seed);
  double older_t = t - 1000.0;
  unsigned channel = 0;
  std::uint16_t r = 30000, g = 20000, b = 10000, nir = 40000;
  std::int16_t angle = -3000;
  std::uint16_t source = 17;
  std::size_t i = 0;
  while (i < count) {
    if (rng() % 40 == 0) channel = static_cast<unsigned>(rng() % channels);
    if (rng() % 500 == 0) {
      std::swap(t, older_t);  // back to another time sequence
    } else if (rng() % 300 == 0) {
      t += 1000.0 + double(rng() % 100000);  // a jump
    } else {
      t += 0.00001 * (1 + (rng() % 50 == 0 ? rng() % 20 : 0));
    }
    if (rng() % 2000 == 0) ++source;
    const unsigned returns = 1 + static_cast<unsigned>(rng() % 5 == 0 ? rng() % 5 : 0);
    for (unsigned ret = 1; ret <= returns && i < count; ++ret, ++i) {
      std::uint8_t* p = out.data() + i * record;
      x += static_cast<std::int32_t>(rng() % 41) - 20;
      y += static_cast<std::int32_t>(rng() % 41) - 18;
      z += static_cast<std::int32_t>(rng() % 201) - 100 - static_cast<std::int32_t>(ret) * 50;
      storeLittleEndian<std::int32_t>(p, x);
      storeLittleEndian<std::int32_t>(p + 4, y);
      storeLittleEndian<std::int32_t>(p + 8, z);
      storeLittleEndian<std::uint16_t>(p + 12, static_cast<std::uint16_t>(500 + rng() % 3000 / ret));
      p[14] = static_cast<std::uint8_t>(ret | (returns << 4));
      const unsigned class_flags = rng() % 100 == 0 ? static_cast<unsigned>(rng() % 16) : 0u;
      const unsigned scan_dir = (i / 300) % 2, edge = (i % 300 == 299) ? 1u : 0u;
      p[15] = static_cast<std::uint8_t>(class_flags | (channel << 4) | (scan_dir << 6) | (edge << 7));
      p[16] = static_cast<std::uint8_t>(rng() % 10 == 0 ? rng() % 40 : 2);
      p[17] = static_cast<std::uint8_t>(rng() % 1000 == 0 ? rng() : 7);
      if (ret == 1 && rng() % 3 == 0) angle = static_cast<std::int16_t>(angle + 1);
      storeLittleEndian<std::int16_t>(p + 18, angle);
      storeLittleEndian<std::uint16_t>(p + 20, source);
      storeLittleEndian<double>(p + 22, t);
      std::size_t at = 30;
      if (format >= 7) {
        if (rng() % 4 == 0) {
          r = static_cast<std::uint16_t>(r + rng() % 512 - 256);
          g = static_cast<std::uint16_t>(g + rng() % 512 - 256);
          b = static_cast<std::uint16_t>(b + rng() % 512 - 256);
        }
        const bool grey = rng() % 20 == 0;
        storeLittleEndian<std::uint16_t>(p + at, r);
        storeLittleEndian<std::uint16_t>(p + at + 2, grey ? r : g);
        storeLittleEndian<std::uint16_t>(p + at + 4, grey ? r : b);
        at += 6;
        if (format == 8) {
          if (rng() % 3 == 0) nir = static_cast<std::uint16_t>(nir + rng() % 64 - 32);
          storeLittleEndian<std::uint16_t>(p + at, nir);
          at += 2;
        }
      }
      for (std::uint16_t e = 0; e < extra; ++e) {
        // byte 0 constant, byte 1 a counter, the rest noisy
        p[at + e] = e == 0 ? 42 : (e == 1 ? static_cast<std::uint8_t>(i) : static_cast<std::uint8_t>(rng() % 8));
      }
    }
  }
  return out;
}

Bytes decodeAll(const std::vector<Item>& items, const std::string& chunk, std::size_t count) {
  Bytes out(recordLength(items) * count);
  decodeChunkLayered(items, reinterpret_cast<const std::uint8_t*>(chunk.data()), chunk.size(), count, out.data());
  return out;
}

// The index of the first record that differs, or -1.
long firstDifference(const Bytes& a, const Bytes& b, std::size_t record) {
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i] != b[i]) return static_cast<long>(i / record);
  }
  return -1;
}

void expectRoundTrip(const std::vector<Item>& items, const Bytes& records, const std::string& what) {
  const std::size_t record = recordLength(items);
  const std::size_t count = records.size() / record;
  const std::string chunk = encodeChunkLayered(items, records.data(), count);
  const Bytes back = decodeAll(items, chunk, count);
  ASSERT_EQ(back.size(), records.size());
  EXPECT_EQ(firstDifference(records, back, record), -1) << what;
}

std::vector<std::uint32_t> layerSizes(const std::vector<Item>& items, const std::string& chunk) {
  std::size_t layers = 9;
  for (const Item& i : items) {
    if (i.type == ItemType::Rgb14) layers += 1;
    if (i.type == ItemType::RgbNir14) layers += 2;
    if (i.type == ItemType::Byte14) layers += i.size;
  }
  std::vector<std::uint32_t> sizes;
  const auto* p = reinterpret_cast<const std::uint8_t*>(chunk.data()) + recordLength(items) + 4;
  for (std::size_t l = 0; l < layers; ++l) sizes.push_back(loadLittleEndian<std::uint32_t>(p + 4 * l));
  return sizes;
}

TEST(LazLayered, RandomRecordsRoundTrip) {
  for (int format : {6, 7, 8}) {
    for (std::uint16_t extra : {0, 1, 5}) {
      const auto items = itemsFor(format, extra);
      for (std::size_t count : {1u, 2u, 3u, 100u, 3000u}) {
        const Bytes records = randomRecords(recordLength(items), count, 1000 * format + 10 * extra + count);
        expectRoundTrip(items, records,
                        "format " + std::to_string(format) + " extra " + std::to_string(extra) + " n " +
                            std::to_string(count));
      }
    }
  }
}

TEST(LazLayered, ScannerRecordsRoundTripAndCompress) {
  for (int format : {6, 7, 8}) {
    for (std::uint16_t extra : {0, 3}) {
      const auto items = itemsFor(format, extra);
      const std::size_t count = 50000;
      const Bytes records = scannerRecords(format, extra, count, 7 + format + extra);
      const std::string chunk = encodeChunkLayered(items, records.data(), count);
      const Bytes back = decodeAll(items, chunk, count);
      EXPECT_EQ(firstDifference(records, back, recordLength(items)), -1) << "format " << format << " extra " << extra;
      // A real compressor: well under half the raw size on data like this.
      EXPECT_LT(chunk.size(), records.size() / 2) << "format " << format;
    }
  }
}

TEST(LazLayered, SingleChannelAndChannelSwitchesEveryPoint) {
  const auto items = itemsFor(8, 2);
  const std::size_t record = recordLength(items);
  Bytes one = scannerRecords(8, 2, 5000, 3, 1);
  expectRoundTrip(items, one, "one channel");
  Bytes every = scannerRecords(8, 2, 5000, 4);
  for (std::size_t i = 0; i < 5000; ++i) {
    std::uint8_t& b = every[i * record + 15];
    b = static_cast<std::uint8_t>((b & 0xCF) | (((i * 7 / 3) % 4) << 4));
  }
  expectRoundTrip(items, every, "channel changing every point");
}

TEST(LazLayered, GpsTimeEdgeCases) {
  // Jumps far beyond 32 bits, back and forth between sequences, -0.0, NaN, huge multipliers.
  const auto items = itemsFor(6, 0);
  const std::size_t record = recordLength(items);
  const std::vector<double> times = {0.0, -0.0, 1.0, 1.0, 1e300, 1.0, 1.0 + 1e-12, 5e9, 2.0, 1e300,
                                     std::nan(""), 3.0, 3.0000001, 3.0000002, 3.0000003, 3.0000013,
                                     3.0000014, 3.0000015, 2.9999, 2.9998, 2.9997, -7.5, 1e-300, 4.0};
  Bytes records(record * times.size() * 20, 0);
  for (std::size_t i = 0; i < records.size() / record; ++i) {
    std::uint8_t* p = records.data() + i * record;
    p[14] = 0x11;
    storeLittleEndian<double>(p + 22, times[(i * 5 + i / 7) % times.size()] + (i % 3 == 0 ? 0.0 : double(i) * 1e-6));
  }
  expectRoundTrip(items, records, "gps times");
}

TEST(LazLayered, UnchangedLayersAreLeftOut) {
  const auto items = itemsFor(7, 2);
  const std::size_t record = recordLength(items);
  const std::size_t count = 400;
  Bytes records(record * count, 0);
  for (std::size_t i = 0; i < count; ++i) {
    std::uint8_t* p = records.data() + i * record;
    storeLittleEndian<std::int32_t>(p, static_cast<std::int32_t>(i * 3));
    storeLittleEndian<std::int32_t>(p + 4, static_cast<std::int32_t>(i * 2));
    p[14] = 0x11;
    p[16] = 2;
    storeLittleEndian<std::uint16_t>(p + 12, static_cast<std::uint16_t>(i % 77));
    p[30] = p[32] = p[34] = 9;  // a constant grey
    p[36] = 1;              // extra byte 0 constant
    p[37] = static_cast<std::uint8_t>(i);  // extra byte 1 changing
  }
  const std::string chunk = encodeChunkLayered(items, records.data(), count);
  const auto sizes = layerSizes(items, chunk);
  ASSERT_EQ(sizes.size(), 12u);
  EXPECT_GT(sizes[0], 0u);   // XY
  EXPECT_GT(sizes[1], 0u);   // Z is always stored
  EXPECT_EQ(sizes[2], 0u);   // classification
  EXPECT_EQ(sizes[3], 0u);   // flags
  EXPECT_GT(sizes[4], 0u);   // intensity
  EXPECT_EQ(sizes[5], 0u);   // scan angle
  EXPECT_EQ(sizes[6], 0u);   // user data
  EXPECT_EQ(sizes[7], 0u);   // point source
  EXPECT_EQ(sizes[8], 0u);   // GPS time
  EXPECT_EQ(sizes[9], 0u);   // RGB
  EXPECT_EQ(sizes[10], 0u);  // extra byte 0
  EXPECT_GT(sizes[11], 0u);  // extra byte 1
  EXPECT_EQ(firstDifference(records, decodeAll(items, chunk, count), record), -1);
}

TEST(LazLayered, ZeroAndOnePointChunks) {
  const auto items = itemsFor(7, 0);
  const Bytes one = randomRecords(recordLength(items), 1, 5);
  EXPECT_TRUE(encodeChunkLayered(items, one.data(), 0).empty());
  const std::string chunk = encodeChunkLayered(items, one.data(), 1);
  EXPECT_EQ(decodeAll(items, chunk, 1), one);
  // A bare first record (no count, no layers) is accepted for a one-point chunk.
  EXPECT_EQ(decodeAll(items, chunk.substr(0, one.size()), 1), one);
}

std::size_t chunkErrorPoint(const std::vector<Item>& items, const std::string& chunk, std::size_t count) {
  Bytes out(recordLength(items) * count);
  try {
    decodeChunkLayered(items, reinterpret_cast<const std::uint8_t*>(chunk.data()), chunk.size(), count, out.data());
  } catch (const ChunkError& e) {
    EXPECT_LT(e.point, count) << e.what();
    return e.point;
  }
  ADD_FAILURE() << "no ChunkError";
  return count;
}

TEST(LazLayered, TruncatedChunksThrowChunkError) {
  const auto items = itemsFor(8, 2);
  const std::size_t count = 2000;
  const Bytes records = scannerRecords(8, 2, count, 11);
  const std::string chunk = encodeChunkLayered(items, records.data(), count);
  for (std::size_t keep : {std::size_t(0), std::size_t(10), recordLength(items), recordLength(items) + 2,
                           recordLength(items) + 20, chunk.size() / 2, chunk.size() - 1}) {
    const std::size_t point = chunkErrorPoint(items, chunk.substr(0, keep), count);
    EXPECT_LE(point, 1u) << "cut to " << keep;
  }
}

TEST(LazLayered, LayerThatRunsOutNamesTheLastPointsItReached) {
  const auto items = itemsFor(7, 0);
  const std::size_t record = recordLength(items);
  const std::size_t count = 3000;
  const Bytes records = scannerRecords(7, 0, count, 12);
  std::string chunk = encodeChunkLayered(items, records.data(), count);
  // Take 60 bytes off the end of the XY layer (and say so in the size table): its stream runs
  // out near the end of the chunk.
  const std::size_t table = record + 4;
  const std::uint32_t xy = loadLittleEndian<std::uint32_t>(reinterpret_cast<const std::uint8_t*>(chunk.data()) + table);
  const std::size_t layers_at = table + 4 * 10;
  ASSERT_GT(xy, 100u);
  chunk.erase(layers_at + xy - 60, 60);
  unsigned char b[4];
  storeLittleEndian<std::uint32_t>(b, xy - 60);
  chunk.replace(table, 4, reinterpret_cast<const char*>(b), 4);
  const std::size_t point = chunkErrorPoint(items, chunk, count);
  EXPECT_GT(point, count / 2);
}

TEST(LazLayered, LayerSizesBeyondTheChunkAndWrongCountsThrow) {
  const auto items = itemsFor(6, 1);
  const std::size_t record = recordLength(items);
  const std::size_t count = 500;
  const Bytes records = scannerRecords(6, 1, count, 13);
  const std::string chunk = encodeChunkLayered(items, records.data(), count);
  // the chunk table disagrees with the count in the chunk
  EXPECT_EQ(chunkErrorPoint(items, chunk, count - 1), 1u);
  EXPECT_EQ(chunkErrorPoint(items, chunk, count + 1), 1u);
  // a layer claiming 4 GiB
  std::string huge = chunk;
  for (int k = 0; k < 4; ++k) huge[record + 4 + 4 * 1 + k] = '\xff';
  EXPECT_EQ(chunkErrorPoint(items, huge, count), 1u);
  // an empty XY layer
  std::string no_xy = chunk;
  for (int k = 0; k < 4; ++k) no_xy[record + 4 + k] = '\0';
  EXPECT_EQ(chunkErrorPoint(items, no_xy, count), 1u);
}

TEST(LazLayered, ChunkTableClaimsAllocateOnlyWhatDecodes) {
  // The vector decoder sizes its output from the points it decodes, not from the chunk table's
  // claim: a wrong claim, or a stored count as large as the claim, costs no big allocation.
  const auto items = itemsFor(7, 0);
  const std::size_t count = 1500, record = recordLength(items);
  const Bytes records = scannerRecords(7, 0, count, 3);
  const std::string chunk = encodeChunkLayered(items, records.data(), count);
  const auto* data = reinterpret_cast<const std::uint8_t*>(chunk.data());
  Bytes out;
  EXPECT_THROW(decodeChunkLayered(items, data, chunk.size(), std::size_t(1) << 30, out), ChunkError);
  EXPECT_LT(out.capacity(), std::size_t(1) << 20);
  const std::uint32_t claim = 400000000u;  // 400 M points x 36 bytes = 14 GB
  std::string forged = chunk;
  storeLittleEndian<std::uint32_t>(reinterpret_cast<std::uint8_t*>(forged.data()) + record, claim);
  Bytes grown;
  EXPECT_THROW(decodeChunkLayered(items, reinterpret_cast<const std::uint8_t*>(forged.data()), forged.size(), claim, grown),
               ChunkError);
  EXPECT_LT(grown.capacity(), std::size_t(256) << 20);
  // And a good chunk decodes to the records.
  Bytes good;
  decodeChunkLayered(items, data, chunk.size(), count, good);
  EXPECT_EQ(good, records);
}

TEST(LazLayered, CorruptLayersNeverReadOutside) {
  // Flipped bytes give wrong points or a ChunkError, never a crash or a read out of bounds
  // (run under the sanitizers in CI).
  const auto items = itemsFor(8, 3);
  const std::size_t count = 1500;
  const Bytes records = scannerRecords(8, 3, count, 14);
  const std::string chunk = encodeChunkLayered(items, records.data(), count);
  std::mt19937 rng(99);
  const std::size_t header = recordLength(items) + 4 + 4 * (9 + 2 + 3);
  int errors = 0;
  for (int trial = 0; trial < 60; ++trial) {
    std::string bad = chunk;
    for (int k = 0; k < 5; ++k) bad[header + rng() % (bad.size() - header)] ^= static_cast<char>(1 + rng() % 255);
    Bytes out(recordLength(items) * count);
    try {
      decodeChunkLayered(items, reinterpret_cast<const std::uint8_t*>(bad.data()), bad.size(), count, out.data());
    } catch (const ChunkError& e) {
      EXPECT_LT(e.point, count);
      ++errors;
    }
  }
  SUCCEED() << errors << " of 60 corrupt chunks reported";
}

TEST(LazLayered, InvalidItemListsAreRefused) {
  const Bytes records = randomRecords(36, 4, 1);
  Bytes out(36 * 4);
  const std::vector<Item> rgb_first{{ItemType::Rgb14, 6, 3}, {ItemType::Point14, 30, 3}};
  EXPECT_THROW(decodeChunkLayered(rgb_first, records.data(), records.size(), 4, out.data()), ChunkError);
  const std::vector<Item> wrong_size{{ItemType::Point14, 28, 3}};
  EXPECT_THROW(encodeChunkLayered(wrong_size, records.data(), 4), ChunkError);
  const std::vector<Item> v2{{ItemType::Point14, 30, 2}};
  EXPECT_THROW(encodeChunkLayered(v2, records.data(), 4), ChunkError);
}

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
