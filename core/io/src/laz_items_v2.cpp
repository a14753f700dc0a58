// LASzip version 2 item coders (see laz_items_v2.hpp). The prediction rules and model contexts
// are those of the published format, so that files written by LASzip, laz-perf or laz-rs decode
// and ours decode there; the comments say what each step predicts from.
#include "laz_items_v2.hpp"

#include <algorithm>
#include <cstring>

#include "little_endian.hpp"

namespace mapstation::io::detail::laz {
namespace {

template <typename T>
T load(const std::uint8_t* p) { return loadLittleEndian<T>(p); }
template <typename T>
void store(std::uint8_t* p, T v) { storeLittleEndian<T>(p, v); }

std::uint8_t fold(std::int32_t v) { return static_cast<std::uint8_t>(v & 0xFF); }
std::int32_t clampByte(std::int32_t v) { return v < 0 ? 0 : (v > 255 ? 255 : v); }
std::int32_t wrapAdd(std::int32_t a, std::int32_t b) {
  return static_cast<std::int32_t>(static_cast<std::uint32_t>(a) + static_cast<std::uint32_t>(b));
}
std::int32_t wrapSub(std::int32_t a, std::int32_t b) {
  return static_cast<std::int32_t>(static_cast<std::uint32_t>(a) - static_cast<std::uint32_t>(b));
}
std::int64_t wrapAdd64(std::int64_t a, std::int64_t b) {
  return static_cast<std::int64_t>(static_cast<std::uint64_t>(a) + static_cast<std::uint64_t>(b));
}
std::int32_t wrapMul(std::int32_t a, std::int32_t b) {
  return static_cast<std::int32_t>(static_cast<std::uint32_t>(a) * static_cast<std::uint32_t>(b));
}

// Contexts from (number of returns n, return number r): which of 16 "return kinds" a point is
// (first of many, last of two, …) for intensity and x/y, and |n - r| for the height. The tables
// also give distinct contexts to the "impossible" pairs some files contain (r > n, zeros).
constexpr std::uint8_t kReturnKind[8][8] = {
    {15, 14, 13, 12, 11, 10, 9, 8},   {14, 0, 1, 3, 6, 10, 10, 9},    {13, 1, 2, 4, 7, 11, 11, 10},
    {12, 3, 4, 5, 8, 12, 12, 11},     {11, 6, 7, 8, 9, 13, 13, 12},   {10, 10, 11, 12, 13, 14, 14, 13},
    {9, 10, 11, 12, 13, 14, 15, 14},  {8, 9, 10, 11, 12, 13, 14, 15},
};
constexpr std::uint8_t kReturnLevel[8][8] = {
    {0, 1, 2, 3, 4, 5, 6, 7}, {1, 0, 1, 2, 3, 4, 5, 6}, {2, 1, 0, 1, 2, 3, 4, 5}, {3, 2, 1, 0, 1, 2, 3, 4},
    {4, 3, 2, 1, 0, 1, 2, 3}, {5, 4, 3, 2, 1, 0, 1, 2}, {6, 5, 4, 3, 2, 1, 0, 1}, {7, 6, 5, 4, 3, 2, 1, 0},
};

// Bit lengths of the last x (and y) correctors select the y (and z) contexts: even values only,
// capped.
std::uint32_t evenCapped(std::uint32_t k, std::uint32_t cap) { return k < cap ? (k & ~1u) : cap; }

// Record offsets of point10.
constexpr int kX = 0, kY = 4, kZ = 8, kIntensity = 12, kFlags = 14, kClass = 15, kAngle = 16, kUser = 17,
              kSource = 18;

}  // namespace

// ---- Median5 -----------------------------------------------------------------------------------

void Median5::add(std::int32_t x) {
  // The five values stay sorted; each new value pushes out the oldest extreme on the side
  // alternately chosen, so the median follows the recent values.
  auto& v = v_;
  if (high_) {
    if (x < v[2]) {
      v[4] = v[3];
      v[3] = v[2];
      if (x < v[0]) {
        v[2] = v[1];
        v[1] = v[0];
        v[0] = x;
      } else if (x < v[1]) {
        v[2] = v[1];
        v[1] = x;
      } else {
        v[2] = x;
      }
    } else {
      if (x < v[3]) {
        v[4] = v[3];
        v[3] = x;
      } else {
        v[4] = x;
      }
      high_ = false;
    }
  } else {
    if (v[2] < x) {
      v[0] = v[1];
      v[1] = v[2];
      if (v[4] < x) {
        v[2] = v[3];
        v[3] = v[4];
        v[4] = x;
      } else if (v[3] < x) {
        v[2] = v[3];
        v[3] = x;
      } else {
        v[2] = x;
      }
    } else {
      if (v[1] < x) {
        v[0] = v[1];
        v[1] = x;
      } else {
        v[0] = x;
      }
      high_ = true;
    }
  }
}

// ---- point10 -----------------------------------------------------------------------------------

Point10Coder::Point10Coder()
    : changed_(64),
      scan_angle_{SymbolModel(256), SymbolModel(256)},
      ic_intensity_(16, 4),
      ic_source_(16),
      ic_dx_(32, 2),
      ic_dy_(32, 22),
      ic_z_(32, 20) {}

SymbolModel& Point10Coder::model(std::array<std::unique_ptr<SymbolModel>, 256>& models, std::uint8_t previous) {
  auto& slot = models[previous];
  if (!slot) slot = std::make_unique<SymbolModel>(256);
  return *slot;
}

void Point10Coder::init(const std::uint8_t* first) {
  // Coders are made fresh for each chunk, so only the prediction state needs setting.
  std::memcpy(last_, first, 20);
  last_[kIntensity] = last_[kIntensity + 1] = 0;  // the format predicts intensity from 0 at first
}

void Point10Coder::decode(ArithmeticDecoder& dec, std::uint8_t* out) {
  // Which of flags, intensity, classification, scan angle, user data, source id changed (bits
  // 5..0); unchanged fields keep the previous record's value.
  const std::uint32_t changed = dec.decodeSymbol(changed_);
  unsigned r, n, m, l;
  auto kinds = [&] {
    r = last_[kFlags] & 7u;
    n = (last_[kFlags] >> 3) & 7u;
    m = kReturnKind[n][r];
    l = kReturnLevel[n][r];
  };
  if (changed != 0) {
    if (changed & 32) last_[kFlags] = static_cast<std::uint8_t>(dec.decodeSymbol(model(flags_, last_[kFlags])));
    kinds();
    if (changed & 16) {
      const auto intensity =
          static_cast<std::uint16_t>(ic_intensity_.decompress(dec, last_intensity_[m], m < 3 ? m : 3));
      last_intensity_[m] = intensity;
    }
    store<std::uint16_t>(last_ + kIntensity, last_intensity_[m]);
    if (changed & 8) last_[kClass] = static_cast<std::uint8_t>(dec.decodeSymbol(model(classification_, last_[kClass])));
    if (changed & 4) {
      const std::uint32_t delta = dec.decodeSymbol(scan_angle_[(last_[kFlags] >> 6) & 1u]);
      last_[kAngle] = fold(static_cast<std::int32_t>(delta + last_[kAngle]));
    }
    if (changed & 2) last_[kUser] = static_cast<std::uint8_t>(dec.decodeSymbol(model(user_data_, last_[kUser])));
    if (changed & 1) {
      store<std::uint16_t>(last_ + kSource, static_cast<std::uint16_t>(ic_source_.decompress(dec, load<std::uint16_t>(last_ + kSource))));
    }
  } else {
    kinds();
  }

  // x and y: the difference to the previous point, predicted by the median of the last five
  // differences of points of the same return kind; z: predicted by the last z at this level.
  const std::int32_t dx = ic_dx_.decompress(dec, dx_median_[m].get(), n == 1);
  store<std::int32_t>(last_ + kX, wrapAdd(load<std::int32_t>(last_ + kX), dx));
  dx_median_[m].add(dx);
  const std::uint32_t kx = ic_dx_.k();
  const std::int32_t dy = ic_dy_.decompress(dec, dy_median_[m].get(), (n == 1) + evenCapped(kx, 20));
  store<std::int32_t>(last_ + kY, wrapAdd(load<std::int32_t>(last_ + kY), dy));
  dy_median_[m].add(dy);
  const std::uint32_t kxy = (ic_dx_.k() + ic_dy_.k()) / 2;
  const std::int32_t z = ic_z_.decompress(dec, last_z_[l], (n == 1) + evenCapped(kxy, 18));
  store<std::int32_t>(last_ + kZ, z);
  last_z_[l] = z;
  std::memcpy(out, last_, 20);
}

void Point10Coder::encode(ArithmeticEncoder& enc, const std::uint8_t* in) {
  const unsigned r = in[kFlags] & 7u, n = (in[kFlags] >> 3) & 7u;
  const unsigned m = kReturnKind[n][r], l = kReturnLevel[n][r];
  const std::uint16_t intensity = load<std::uint16_t>(in + kIntensity);
  const std::uint32_t changed = (std::uint32_t(last_[kFlags] != in[kFlags]) << 5) |
                                (std::uint32_t(last_intensity_[m] != intensity) << 4) |
                                (std::uint32_t(last_[kClass] != in[kClass]) << 3) |
                                (std::uint32_t(last_[kAngle] != in[kAngle]) << 2) |
                                (std::uint32_t(last_[kUser] != in[kUser]) << 1) |
                                std::uint32_t(load<std::uint16_t>(last_ + kSource) != load<std::uint16_t>(in + kSource));
  enc.encodeSymbol(changed_, changed);
  if (changed & 32) enc.encodeSymbol(model(flags_, last_[kFlags]), in[kFlags]);
  if (changed & 16) {
    ic_intensity_.compress(enc, last_intensity_[m], intensity, m < 3 ? m : 3);
    last_intensity_[m] = intensity;
  }
  if (changed & 8) enc.encodeSymbol(model(classification_, last_[kClass]), in[kClass]);
  if (changed & 4) {
    enc.encodeSymbol(scan_angle_[(in[kFlags] >> 6) & 1u], fold(std::int32_t(in[kAngle]) - last_[kAngle]));
  }
  if (changed & 2) enc.encodeSymbol(model(user_data_, last_[kUser]), in[kUser]);
  if (changed & 1) ic_source_.compress(enc, load<std::uint16_t>(last_ + kSource), load<std::uint16_t>(in + kSource));

  const std::int32_t dx = wrapSub(load<std::int32_t>(in + kX), load<std::int32_t>(last_ + kX));
  ic_dx_.compress(enc, dx_median_[m].get(), dx, n == 1);
  dx_median_[m].add(dx);
  const std::uint32_t kx = ic_dx_.k();
  const std::int32_t dy = wrapSub(load<std::int32_t>(in + kY), load<std::int32_t>(last_ + kY));
  ic_dy_.compress(enc, dy_median_[m].get(), dy, (n == 1) + evenCapped(kx, 20));
  dy_median_[m].add(dy);
  const std::uint32_t kxy = (ic_dx_.k() + ic_dy_.k()) / 2;
  const std::int32_t z = load<std::int32_t>(in + kZ);
  ic_z_.compress(enc, last_z_[l], z, (n == 1) + evenCapped(kxy, 18));
  last_z_[l] = z;
  std::memcpy(last_, in, 20);
}

// ---- gpstime11 ---------------------------------------------------------------------------------
// Times are coded as the integer difference of their IEEE bit patterns. A difference that fits
// in 32 bits is sent relative to a multiple ("multi") of the previous difference: regular pulses
// give multi = 1. Other symbols mean unchanged, a full 64-bit time (a new sequence), or a switch
// to one of the other three sequences kept.

namespace {
constexpr std::int32_t kMulti = 500;          // largest multiplier coded directly
constexpr std::int32_t kMultiMinus = -10;     // most negative multiplier coded directly
constexpr std::uint32_t kMultiUnchanged = kMulti - kMultiMinus + 1;  // 511
constexpr std::uint32_t kMultiFull = kMulti - kMultiMinus + 2;       // 512: a new 64-bit time
constexpr std::uint32_t kMultiSymbols = kMulti - kMultiMinus + 6;    // 516 (513..515: switch sequence)

bool fits32(std::int64_t v) { return v == static_cast<std::int64_t>(static_cast<std::int32_t>(v)); }
std::int64_t timeBits(const std::uint8_t* p) { return load<std::int64_t>(p); }
}  // namespace

GpsTime11Coder::GpsTime11Coder() : multi_(kMultiSymbols), zero_diff_(6), ic_(32, 9) {}

void GpsTime11Coder::init(const std::uint8_t* first) {
  last_ = next_ = 0;
  time_ = {timeBits(first), 0, 0, 0};
  diff_ = {};
  extreme_count_ = {};
}

void GpsTime11Coder::startSequence(std::int64_t time) {
  next_ = (next_ + 1) & 3u;
  last_ = next_;
  time_[last_] = time;
  diff_[last_] = 0;
  extreme_count_[last_] = 0;
}

void GpsTime11Coder::decode(ArithmeticDecoder& dec, std::uint8_t* out) {
  // A switch to another sequence decodes again from there; bounded, so corrupt data cannot loop.
  for (int hops = 0; hops < 8; ++hops) {
    const std::int64_t previous = time_[last_];
    auto readFull = [&] {
      const auto high = static_cast<std::uint32_t>(ic_.decompress(dec, static_cast<std::int32_t>(static_cast<std::uint64_t>(previous) >> 32), 8));
      const std::uint32_t low = dec.readInt();
      startSequence(static_cast<std::int64_t>((std::uint64_t(high) << 32) | low));
    };
    if (diff_[last_] == 0) {
      const std::uint32_t symbol = dec.decodeSymbol(zero_diff_);
      if (symbol == 1) {
        diff_[last_] = ic_.decompress(dec, 0, 0);
        time_[last_] = wrapAdd64(previous, diff_[last_]);
        extreme_count_[last_] = 0;
      } else if (symbol == 2) {
        readFull();
      } else if (symbol > 2) {
        last_ = (last_ + symbol - 2) & 3u;
        continue;
      }
    } else {
      const std::uint32_t symbol = dec.decodeSymbol(multi_);
      auto extreme = [&](std::int32_t diff) {
        if (++extreme_count_[last_] > 3) {
          diff_[last_] = diff;
          extreme_count_[last_] = 0;
        }
      };
      const std::int32_t last_diff = diff_[last_];
      if (symbol == 1) {
        time_[last_] = wrapAdd64(previous, ic_.decompress(dec, last_diff, 1));
        extreme_count_[last_] = 0;
      } else if (symbol < kMultiUnchanged) {
        std::int32_t diff;
        const auto multi = static_cast<std::int32_t>(symbol);
        if (multi == 0) {
          diff = ic_.decompress(dec, 0, 7);
          extreme(diff);
        } else if (multi < kMulti) {
          diff = ic_.decompress(dec, wrapMul(multi, last_diff), multi < 10 ? 2 : 3);
        } else if (multi == kMulti) {
          diff = ic_.decompress(dec, wrapMul(kMulti, last_diff), 4);
          extreme(diff);
        } else {
          const std::int32_t negative = kMulti - multi;  // -1 .. -10
          if (negative > kMultiMinus) {
            diff = ic_.decompress(dec, wrapMul(negative, last_diff), 5);
          } else {
            diff = ic_.decompress(dec, wrapMul(kMultiMinus, last_diff), 6);
            extreme(diff);
          }
        }
        time_[last_] = wrapAdd64(previous, diff);
      } else if (symbol == kMultiFull) {
        readFull();
      } else if (symbol > kMultiFull) {
        last_ = (last_ + symbol - kMultiFull) & 3u;
        continue;
      }
    }
    break;
  }
  store<std::int64_t>(out, time_[last_]);
}

void GpsTime11Coder::encode(ArithmeticEncoder& enc, const std::uint8_t* in) {
  const std::int64_t time = timeBits(in);
  for (;;) {
    const std::int64_t previous = time_[last_];
    const bool zero = diff_[last_] == 0;
    SymbolModel& model = zero ? zero_diff_ : multi_;
    if (time == previous) {
      enc.encodeSymbol(model, zero ? 0 : kMultiUnchanged);
      return;
    }
    const std::int64_t diff64 = static_cast<std::int64_t>(static_cast<std::uint64_t>(time) - static_cast<std::uint64_t>(previous));
    if (fits32(diff64)) {
      const auto diff = static_cast<std::int32_t>(diff64);
      if (zero) {
        enc.encodeSymbol(zero_diff_, 1);
        ic_.compress(enc, 0, diff, 0);
        diff_[last_] = diff;
        extreme_count_[last_] = 0;
      } else {
        const std::int32_t last_diff = diff_[last_];
        auto extreme = [&] {
          if (++extreme_count_[last_] > 3) {
            diff_[last_] = diff;
            extreme_count_[last_] = 0;
          }
        };
        // The multiplier is the float ratio rounded half away from zero, as the format does it.
        float ratio = static_cast<float>(diff) / static_cast<float>(last_diff);
        ratio = std::clamp(ratio, -1e9f, 1e9f);
        const auto multi = static_cast<std::int32_t>(ratio >= 0 ? ratio + 0.5f : ratio - 0.5f);
        if (multi == 1) {
          enc.encodeSymbol(multi_, 1);
          ic_.compress(enc, last_diff, diff, 1);
          extreme_count_[last_] = 0;
        } else if (multi > 0) {
          if (multi < kMulti) {
            enc.encodeSymbol(multi_, static_cast<std::uint32_t>(multi));
            ic_.compress(enc, wrapMul(multi, last_diff), diff, multi < 10 ? 2 : 3);
          } else {
            enc.encodeSymbol(multi_, kMulti);
            ic_.compress(enc, wrapMul(kMulti, last_diff), diff, 4);
            extreme();
          }
        } else if (multi < 0) {
          if (multi > kMultiMinus) {
            enc.encodeSymbol(multi_, static_cast<std::uint32_t>(kMulti - multi));
            ic_.compress(enc, wrapMul(multi, last_diff), diff, 5);
          } else {
            enc.encodeSymbol(multi_, static_cast<std::uint32_t>(kMulti - kMultiMinus));
            ic_.compress(enc, wrapMul(kMultiMinus, last_diff), diff, 6);
            extreme();
          }
        } else {
          enc.encodeSymbol(multi_, 0);
          ic_.compress(enc, 0, diff, 7);
          extreme();
        }
      }
      time_[last_] = time;
      return;
    }
    // Too far for 32 bits: maybe it continues one of the other sequences.
    bool switched = false;
    for (unsigned i = 1; i < 4 && !switched; ++i) {
      const std::int64_t other = static_cast<std::int64_t>(static_cast<std::uint64_t>(time) - static_cast<std::uint64_t>(time_[(last_ + i) & 3u]));
      if (fits32(other)) {
        enc.encodeSymbol(model, zero ? i + 2 : kMultiFull + i);
        last_ = (last_ + i) & 3u;
        switched = true;
      }
    }
    if (switched) continue;
    enc.encodeSymbol(model, zero ? 2 : kMultiFull);
    ic_.compress(enc, static_cast<std::int32_t>(static_cast<std::uint64_t>(previous) >> 32),
                 static_cast<std::int32_t>(static_cast<std::uint64_t>(time) >> 32), 8);
    enc.writeInt(static_cast<std::uint32_t>(static_cast<std::uint64_t>(time)));
    startSequence(time);
    return;
  }
}

// ---- rgb12 -------------------------------------------------------------------------------------
// A symbol says which of the six colour bytes changed (bits 0-5) and whether green and blue
// differ from red at all (bit 6). Red's bytes are sent as differences; green and blue are
// predicted by adding red's change (and for blue, the mean of red's and green's) to their
// previous value.

Rgb12Coder::Rgb12Coder()
    : used_(128),
      diff_{SymbolModel(256), SymbolModel(256), SymbolModel(256), SymbolModel(256), SymbolModel(256), SymbolModel(256)} {}

void Rgb12Coder::init(const std::uint8_t* first) {
  for (int c = 0; c < 3; ++c) last_[c] = load<std::uint16_t>(first + 2 * c);
}

void Rgb12Coder::decode(ArithmeticDecoder& dec, std::uint8_t* out) {
  const std::uint32_t used = dec.decodeSymbol(used_);
  std::array<std::uint16_t, 3> c{};
  auto lo = [](std::uint16_t v) { return std::int32_t(v & 0xFF); };
  auto hi = [](std::uint16_t v) { return std::int32_t(v >> 8); };
  c[0] = used & 1 ? fold(std::int32_t(dec.decodeSymbol(diff_[0])) + lo(last_[0])) : std::uint16_t(lo(last_[0]));
  c[0] |= static_cast<std::uint16_t>((used & 2 ? fold(std::int32_t(dec.decodeSymbol(diff_[1])) + hi(last_[0])) : hi(last_[0])) << 8);
  if (used & 64) {
    std::int32_t d = lo(c[0]) - lo(last_[0]);
    c[1] = used & 4 ? fold(std::int32_t(dec.decodeSymbol(diff_[2])) + clampByte(d + lo(last_[1]))) : std::uint16_t(lo(last_[1]));
    if (used & 16) {
      d = (d + lo(c[1]) - lo(last_[1])) / 2;
      c[2] = fold(std::int32_t(dec.decodeSymbol(diff_[4])) + clampByte(d + lo(last_[2])));
    } else {
      c[2] = std::uint16_t(lo(last_[2]));
    }
    d = hi(c[0]) - hi(last_[0]);
    c[1] |= static_cast<std::uint16_t>(
        (used & 8 ? fold(std::int32_t(dec.decodeSymbol(diff_[3])) + clampByte(d + hi(last_[1]))) : hi(last_[1])) << 8);
    if (used & 32) {
      d = (d + hi(c[1]) - hi(last_[1])) / 2;
      c[2] |= static_cast<std::uint16_t>(fold(std::int32_t(dec.decodeSymbol(diff_[5])) + clampByte(d + hi(last_[2]))) << 8);
    } else {
      c[2] |= static_cast<std::uint16_t>(hi(last_[2]) << 8);
    }
  } else {
    c[1] = c[2] = c[0];
  }
  last_ = c;
  for (int k = 0; k < 3; ++k) store<std::uint16_t>(out + 2 * k, c[k]);
}

void Rgb12Coder::encode(ArithmeticEncoder& enc, const std::uint8_t* in) {
  std::array<std::uint16_t, 3> c{};
  for (int k = 0; k < 3; ++k) c[k] = load<std::uint16_t>(in + 2 * k);
  auto lo = [](std::uint16_t v) { return std::int32_t(v & 0xFF); };
  auto hi = [](std::uint16_t v) { return std::int32_t(v >> 8); };
  std::uint32_t used = 0;
  for (int k = 0; k < 3; ++k) {
    used |= std::uint32_t(lo(c[k]) != lo(last_[k])) << (2 * k);
    used |= std::uint32_t(hi(c[k]) != hi(last_[k])) << (2 * k + 1);
  }
  used |= std::uint32_t(lo(c[0]) != lo(c[1]) || lo(c[0]) != lo(c[2]) || hi(c[0]) != hi(c[1]) || hi(c[0]) != hi(c[2])) << 6;
  enc.encodeSymbol(used_, used);
  std::int32_t dl = 0, dh = 0;
  if (used & 1) {
    dl = lo(c[0]) - lo(last_[0]);
    enc.encodeSymbol(diff_[0], fold(dl));
  }
  if (used & 2) {
    dh = hi(c[0]) - hi(last_[0]);
    enc.encodeSymbol(diff_[1], fold(dh));
  }
  if (used & 64) {
    if (used & 4) enc.encodeSymbol(diff_[2], fold(lo(c[1]) - clampByte(dl + lo(last_[1]))));
    if (used & 16) {
      dl = (dl + lo(c[1]) - lo(last_[1])) / 2;
      enc.encodeSymbol(diff_[4], fold(lo(c[2]) - clampByte(dl + lo(last_[2]))));
    }
    if (used & 8) enc.encodeSymbol(diff_[3], fold(hi(c[1]) - clampByte(dh + hi(last_[1]))));
    if (used & 32) {
      dh = (dh + hi(c[1]) - hi(last_[1])) / 2;
      enc.encodeSymbol(diff_[5], fold(hi(c[2]) - clampByte(dh + hi(last_[2]))));
    }
  }
  last_ = c;
}

// ---- byte (extra bytes) ------------------------------------------------------------------------

ByteCoder::ByteCoder(std::size_t size) : last_(size, 0) {
  models_.reserve(size);
  for (std::size_t i = 0; i < size; ++i) models_.emplace_back(256);
}

void ByteCoder::init(const std::uint8_t* first) { std::memcpy(last_.data(), first, last_.size()); }

void ByteCoder::decode(ArithmeticDecoder& dec, std::uint8_t* out) {
  for (std::size_t i = 0; i < last_.size(); ++i) {
    last_[i] = fold(std::int32_t(last_[i]) + std::int32_t(dec.decodeSymbol(models_[i])));
    out[i] = last_[i];
  }
}

void ByteCoder::encode(ArithmeticEncoder& enc, const std::uint8_t* in) {
  for (std::size_t i = 0; i < last_.size(); ++i) {
    enc.encodeSymbol(models_[i], fold(std::int32_t(in[i]) - last_[i]));
    last_[i] = in[i];
  }
}

}  // namespace mapstation::io::detail::laz
