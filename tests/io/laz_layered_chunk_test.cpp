// The LAS 1.4 layered LAZ items (core/io/src/laz_layered.cpp, laz_point14.cpp, laz_rgb14.cpp,
// laz_byte14.cpp) chunk by chunk: chunks of formats 6, 7 and 8 with extra bytes round-trip to the
// byte, both for random records and for records shaped like a multi-channel scanner's; layers
// whose values never change are left out; damaged chunks give a ChunkError naming a sensible
// point. (Real files and the public API: laz_layered_file_test.cpp.)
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
#include "laz_layered_records.hpp"
#include "little_endian.hpp"
#include "mapstation/io/las.hpp"
#include "mapstation/io/laz.hpp"

namespace mapstation::io::detail::laz {
namespace {

Bytes decodeAll(const std::vector<Item>& items, const std::string& chunk, std::size_t count) {
  Bytes out(recordLength(items) * count);
  decodeChunkLayered(items, reinterpret_cast<const std::uint8_t*>(chunk.data()), chunk.size(), count, out.data());
  return out;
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

}  // namespace
}  // namespace mapstation::io::detail::laz
