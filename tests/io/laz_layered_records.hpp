#pragma once
// Records for the LAS 1.4 layered LAZ tests (laz_layered_chunk_test.cpp on chunks,
// laz_layered_file_test.cpp on files): the items of formats 6-8, random records and records
// shaped like a multi-channel scanner's, and where two record sets first differ.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>
#include <vector>

#include "laz_chunk_codec.hpp"
#include "little_endian.hpp"
#include "mapstation/io/las.hpp"

namespace mapstation::io::detail::laz {

using Bytes = std::vector<std::uint8_t>;

// The items of a record of LAS point format 6, 7 or 8 with `extra` extra bytes.
inline std::vector<Item> itemsFor(int format, std::uint16_t extra) {
  std::vector<Item> items{{ItemType::Point14, 30, 3}};
  if (format == 7) items.push_back({ItemType::Rgb14, 6, 3});
  if (format == 8) items.push_back({ItemType::RgbNir14, 8, 3});
  if (extra > 0) items.push_back({ItemType::Byte14, extra, 3});
  return items;
}

inline std::size_t recordLength(const std::vector<Item>& items) {
  std::size_t n = 0;
  for (const Item& i : items) n += i.size;
  return n;
}

inline Bytes randomRecords(std::size_t record, std::size_t count, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  Bytes out(record * count);
  for (auto& b : out) b = static_cast<std::uint8_t>(rng());
  return out;
}

// Records like a scanner's: up to four channels taking turns in bursts, pulses of 1-5 returns
// sharing one GPS time, regular time steps with occasional jumps (and returns to an older
// time sequence), slowly moving coordinates, scan angle and colour, a mostly constant class.
inline Bytes scannerRecords(int format, std::uint16_t extra, std::size_t count, std::uint64_t seed, int channels = 4) {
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

// The index of the first record that differs, or -1.
inline long firstDifference(const Bytes& a, const Bytes& b, std::size_t record) {
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i] != b[i]) return static_cast<long>(i / record);
  }
  return -1;
}

}  // namespace mapstation::io::detail::laz
