// The point14 item (compressor version 3): the 30 bytes every LAS 1.4 record of formats 6-8
// starts with, coded as nine layers. What changed against the last point of the same scanner
// channel (channel, point source, GPS time, scan angle, number of returns, return number) goes
// into one 7-bit symbol of the first layer, which also holds X and Y; Z, classification, flags,
// intensity, scan angle, user data, point source and GPS time have a layer each.
#include <cstring>

#include "laz_chunk_codec.hpp"
#include "laz_layered_items.hpp"
#include "little_endian.hpp"

namespace mapstation::io::detail::laz {
namespace {

enum Layer14 : std::size_t {
  kXY, kZ, kClassification, kFlags, kIntensity, kScanAngle, kUserData, kPointSource, kGpsTime, kLayers14
};
constexpr const char* kLayerNames14[kLayers14] = {"channel/returns/XY", "Z", "classification", "flags",
                                                   "intensity", "scan angle", "user data", "point source",
                                                   "GPS time"};

// The fields of a point14 record. `flags` packs edge of flight line (bit 5), scan direction
// (bit 4) and the four classification flags (bits 0-3), as the flags layer codes them.
struct Point14 {
  std::int32_t x = 0, y = 0, z = 0;
  std::uint16_t intensity = 0;
  std::uint32_t return_number = 0, number_of_returns = 0;  // 4 bits each
  std::uint32_t flags = 0;                                 // 6 bits
  std::uint32_t channel = 0;                               // 2 bits
  std::uint32_t classification = 0, user_data = 0;
  std::int16_t scan_angle = 0;
  std::uint16_t point_source = 0;
  std::uint64_t gps_time = 0;  // the double's bits
};

Point14 unpack(const std::uint8_t* r) {
  Point14 p;
  p.x = loadLittleEndian<std::int32_t>(r);
  p.y = loadLittleEndian<std::int32_t>(r + 4);
  p.z = loadLittleEndian<std::int32_t>(r + 8);
  p.intensity = loadLittleEndian<std::uint16_t>(r + 12);
  p.return_number = r[14] & 0x0Fu;
  p.number_of_returns = r[14] >> 4;
  p.flags = (r[15] & 0x0Fu) | ((r[15] >> 2) & 0x30u);
  p.channel = (r[15] >> 4) & 0x03u;
  p.classification = r[16];
  p.user_data = r[17];
  p.scan_angle = loadLittleEndian<std::int16_t>(r + 18);
  p.point_source = loadLittleEndian<std::uint16_t>(r + 20);
  p.gps_time = loadLittleEndian<std::uint64_t>(r + 22);
  return p;
}

void pack(const Point14& p, std::uint8_t* r) {
  storeLittleEndian<std::int32_t>(r, p.x);
  storeLittleEndian<std::int32_t>(r + 4, p.y);
  storeLittleEndian<std::int32_t>(r + 8, p.z);
  storeLittleEndian<std::uint16_t>(r + 12, p.intensity);
  r[14] = static_cast<std::uint8_t>((p.return_number & 0x0F) | (p.number_of_returns << 4));
  r[15] = static_cast<std::uint8_t>((p.flags & 0x0F) | (p.channel << 4) | ((p.flags & 0x30) << 2));
  r[16] = static_cast<std::uint8_t>(p.classification);
  r[17] = static_cast<std::uint8_t>(p.user_data);
  storeLittleEndian<std::int16_t>(r + 18, p.scan_angle);
  storeLittleEndian<std::uint16_t>(r + 20, p.point_source);
  storeLittleEndian<std::uint64_t>(r + 22, p.gps_time);
}

// Which of 6 X/Y predictor sets a (number of returns, return number) pair uses.
constexpr std::uint8_t kReturnMap6[16][16] = {
    {0, 1, 2, 3, 4, 5, 3, 4, 4, 5, 5, 5, 5, 5, 5, 5}, {1, 0, 1, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3},
    {2, 1, 2, 4, 4, 4, 4, 4, 4, 4, 4, 3, 3, 3, 3, 3}, {3, 3, 4, 5, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4},
    {4, 3, 4, 4, 5, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4}, {5, 3, 4, 4, 4, 5, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4},
    {3, 3, 4, 4, 4, 4, 5, 4, 4, 4, 4, 4, 4, 4, 4, 4}, {4, 3, 4, 4, 4, 4, 4, 5, 4, 4, 4, 4, 4, 4, 4, 4},
    {4, 3, 4, 4, 4, 4, 4, 4, 5, 4, 4, 4, 4, 4, 4, 4}, {5, 3, 4, 4, 4, 4, 4, 4, 4, 5, 4, 4, 4, 4, 4, 4},
    {5, 3, 4, 4, 4, 4, 4, 4, 4, 4, 5, 4, 4, 4, 4, 4}, {5, 3, 3, 4, 4, 4, 4, 4, 4, 4, 4, 5, 5, 4, 4, 4},
    {5, 3, 3, 4, 4, 4, 4, 4, 4, 4, 4, 5, 5, 5, 4, 4}, {5, 3, 3, 4, 4, 4, 4, 4, 4, 4, 4, 4, 5, 5, 5, 4},
    {5, 3, 3, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4, 5, 5, 5}, {5, 3, 3, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4, 5, 5}};

// The "penetration level" |n - r| capped at 7: which of 8 last Z values predicts Z.
constexpr std::uint32_t returnLevel8(std::uint32_t n, std::uint32_t r) {
  const std::uint32_t d = n > r ? n - r : r - n;
  return d < 7 ? d : 7;
}

// The running median of the last five values (a prediction of the next X or Y difference).
class Median5 {
 public:
  std::int32_t get() const { return v_[2]; }
  void add(std::int32_t x) {
    // Alternately the lowest or the highest value is dropped, so five values stay sorted.
    if (high_) {
      if (x < v_[2]) {
        v_[4] = v_[3];
        v_[3] = v_[2];
        if (x < v_[0]) {
          v_[2] = v_[1];
          v_[1] = v_[0];
          v_[0] = x;
        } else if (x < v_[1]) {
          v_[2] = v_[1];
          v_[1] = x;
        } else {
          v_[2] = x;
        }
      } else {
        if (x < v_[3]) {
          v_[4] = v_[3];
          v_[3] = x;
        } else {
          v_[4] = x;
        }
        high_ = false;
      }
    } else {
      if (v_[2] < x) {
        v_[0] = v_[1];
        v_[1] = v_[2];
        if (v_[4] < x) {
          v_[2] = v_[3];
          v_[3] = v_[4];
          v_[4] = x;
        } else if (v_[3] < x) {
          v_[2] = v_[3];
          v_[3] = x;
        } else {
          v_[2] = x;
        }
      } else {
        if (v_[1] < x) {
          v_[0] = v_[1];
          v_[1] = x;
        } else {
          v_[0] = x;
        }
        high_ = true;
      }
    }
  }

 private:
  std::array<std::int32_t, 5> v_{};
  bool high_ = true;
};

// GPS time: multipliers of the last difference up to 500 and down to -10 have their own
// symbols; then "a full new time", then "switch to one of the other 3 remembered sequences".
constexpr std::int32_t kMultiMax = 500;
constexpr std::int32_t kMultiMin = -10;
constexpr std::uint32_t kMultiFull = kMultiMax - kMultiMin + 1;      // 511
constexpr std::uint32_t kMultiSymbols = kMultiMax - kMultiMin + 5;  // 515

std::int32_t wrapMul(std::int32_t a, std::int32_t b) {
  return static_cast<std::int32_t>(static_cast<std::uint32_t>(a) * static_cast<std::uint32_t>(b));
}
std::int32_t wrapAdd(std::int32_t a, std::int32_t b) {
  return static_cast<std::int32_t>(static_cast<std::uint32_t>(a) + static_cast<std::uint32_t>(b));
}
std::uint64_t addSigned(std::uint64_t a, std::int32_t d) {
  return a + static_cast<std::uint64_t>(static_cast<std::int64_t>(d));
}
std::uint32_t kContext(std::uint32_t k, std::uint32_t cap) { return k < cap ? (k & ~1u) : cap; }

// Everything one scanner channel remembers within a chunk.
struct Channel14 {
  Point14 last;
  bool last_gps_changed = false;
  std::array<std::uint16_t, 8> last_intensity{};
  std::array<Median5, 12> x_median{}, y_median{};
  std::array<std::int32_t, 8> last_z{};

  // layer channel/returns/XY
  std::vector<SymbolModel> changed_values;  // 8 × 128, by the last point's return kind
  SymbolModel scanner_channel{3};
  std::array<std::unique_ptr<SymbolModel>, 16> number_of_returns, return_number;
  SymbolModel return_number_gps_same{13};
  IntegerCompressor dx{32, 2}, dy{32, 22};
  // the other layers
  IntegerCompressor z{32, 20};
  std::array<std::unique_ptr<SymbolModel>, 64> classification, flags, user_data;
  IntegerCompressor intensity{16, 4}, scan_angle{16, 2}, point_source{16, 1};
  // GPS time: four remembered sequences
  SymbolModel gps_multi{kMultiSymbols}, gps_zero_diff{5};
  IntegerCompressor gps{32, 9};
  std::uint32_t seq_last = 0, seq_next = 0;
  std::array<std::uint64_t, 4> seq_time{};
  std::array<std::int32_t, 4> seq_diff{}, seq_extreme{};

  explicit Channel14(const Point14& from) : last(from) {
    changed_values.reserve(8);
    for (int i = 0; i < 8; ++i) changed_values.emplace_back(128);
    last_intensity.fill(from.intensity);
    last_z.fill(from.z);
    seq_time[0] = from.gps_time;
  }
};

class Point14Coder final : public LayeredItemCoder {
 public:
  std::size_t layerCount() const override { return kLayers14; }
  const char* layerName(std::size_t layer) const override { return kLayerNames14[layer]; }

  void beginDecode(const std::uint8_t* first, const LayerBytes* layers, unsigned& channel) override {
    for (std::size_t i = 0; i < kLayers14; ++i) {
      present_[i] = layers[i].size > 0;
      if (present_[i]) dec_[i].start(layers[i].data, layers[i].size);
    }
    // The first layer always has to be there: it says which attributes changed.
    if (!present_[kXY]) throw ChunkError(0, "the channel/returns/XY layer is empty");
    start(unpack(first), channel);
  }

  void decode(std::uint8_t* out, unsigned& channel) override;
  int overranLayer() const override {
    for (std::size_t i = 0; i < kLayers14; ++i) {
      if (present_[i] && dec_[i].overran()) return static_cast<int>(i);
    }
    return -1;
  }

  void beginEncode(const std::uint8_t* first, unsigned& channel) override {
    for (auto& e : enc_) e = std::make_unique<ArithmeticEncoder>();
    changed_.fill(false);
    changed_[kXY] = changed_[kZ] = true;  // these two layers are always stored
    start(unpack(first), channel);
  }
  void encode(const std::uint8_t* record, unsigned& channel) override;
  std::vector<std::string> finishEncode() override {
    std::vector<std::string> layers(kLayers14);
    for (std::size_t i = 0; i < kLayers14; ++i) {
      std::string bytes = enc_[i]->finish();
      if (changed_[i]) layers[i] = std::move(bytes);
    }
    return layers;
  }

 private:
  void start(const Point14& first, unsigned& channel) {
    for (auto& c : channels_) c.reset();
    current_ = first.channel;
    channels_[current_] = std::make_unique<Channel14>(first);
    channel = current_;
  }
  void decodeGpsTime(Channel14& c);
  void encodeGpsTime(Channel14& c, std::uint64_t time);

  std::array<std::unique_ptr<Channel14>, 4> channels_;
  std::uint32_t current_ = 0;
  std::array<ArithmeticDecoder, kLayers14> dec_;
  std::array<bool, kLayers14> present_{};
  std::array<std::unique_ptr<ArithmeticEncoder>, kLayers14> enc_;
  std::array<bool, kLayers14> changed_{};
};

// The kind of return the last point was: bit 0 first, bit 1 last, bit 2 its GPS time changed.
std::uint32_t lastReturnContext(const Channel14& c) {
  const Point14& l = c.last;
  return (l.return_number == 1 ? 1u : 0u) + (l.return_number >= l.number_of_returns ? 2u : 0u) +
         (c.last_gps_changed ? 4u : 0u);
}

void Point14Coder::decode(std::uint8_t* out, unsigned& channel) {
  Channel14* c = channels_[current_].get();
  ArithmeticDecoder& xy = dec_[kXY];
  const std::uint32_t changed = xy.decodeSymbol(c->changed_values[lastReturnContext(*c)]);

  if (changed & (1u << 6)) {  // another scanner channel: (current + symbol + 1) mod 4
    const std::uint32_t next = (current_ + xy.decodeSymbol(c->scanner_channel) + 1) % 4;
    if (!channels_[next]) channels_[next] = std::make_unique<Channel14>(c->last);
    current_ = next;
    c = channels_[next].get();
    c->last.channel = next;
  }
  const bool point_source_changed = changed & (1u << 5);
  const bool gps_changed = changed & (1u << 4);
  const bool scan_angle_changed = changed & (1u << 3);
  Point14& p = c->last;

  if (changed & (1u << 2)) {
    p.number_of_returns = xy.decodeSymbol(lazyModel(c->number_of_returns[p.number_of_returns], 16));
  }
  const std::uint32_t n = p.number_of_returns;
  const std::uint32_t last_r = p.return_number;
  switch (changed & 3u) {
    case 0: break;
    case 1: p.return_number = (last_r + 1) % 16; break;
    case 2: p.return_number = (last_r + 15) % 16; break;
    default:
      if (gps_changed) {
        p.return_number = xy.decodeSymbol(lazyModel(c->return_number[last_r], 16));
      } else {
        p.return_number = (last_r + xy.decodeSymbol(c->return_number_gps_same) + 2) % 16;
      }
  }
  const std::uint32_t r = p.return_number;
  const std::uint32_t m = kReturnMap6[n][r];
  const std::uint32_t level = returnLevel8(n, r);
  const std::uint32_t cpr = (r == 1 ? 1u : 0u) + (r >= n ? 2u : 0u);
  const std::uint32_t single = n == 1 ? 1u : 0u;
  const std::size_t median = (m << 1) | (gps_changed ? 1u : 0u);

  const std::int32_t dx = c->dx.decompress(xy, c->x_median[median].get(), single);
  p.x = wrapAdd(p.x, dx);
  c->x_median[median].add(dx);
  const std::int32_t dy = c->dy.decompress(xy, c->y_median[median].get(), single + kContext(c->dx.k(), 20));
  p.y = wrapAdd(p.y, dy);
  c->y_median[median].add(dy);

  if (present_[kZ]) {
    const std::uint32_t k = (c->dx.k() + c->dy.k()) / 2;
    p.z = c->z.decompress(dec_[kZ], c->last_z[level], single + kContext(k, 18));
    c->last_z[level] = p.z;
  }
  if (present_[kClassification]) {
    const std::uint32_t ccc = ((p.classification & 0x1F) << 1) + (cpr == 3 ? 1u : 0u);
    p.classification = dec_[kClassification].decodeSymbol(lazyModel(c->classification[ccc], 256));
  }
  if (present_[kFlags]) {
    p.flags = dec_[kFlags].decodeSymbol(lazyModel(c->flags[p.flags], 64));
  }
  if (present_[kIntensity]) {
    const std::size_t slot = (cpr << 1) | (gps_changed ? 1u : 0u);
    p.intensity = static_cast<std::uint16_t>(c->intensity.decompress(dec_[kIntensity], c->last_intensity[slot], cpr));
    c->last_intensity[slot] = p.intensity;
  }
  if (present_[kScanAngle] && scan_angle_changed) {
    p.scan_angle = static_cast<std::int16_t>(c->scan_angle.decompress(dec_[kScanAngle], p.scan_angle, gps_changed));
  }
  if (present_[kUserData]) {
    p.user_data = dec_[kUserData].decodeSymbol(lazyModel(c->user_data[p.user_data / 4], 256));
  }
  if (present_[kPointSource] && point_source_changed) {
    p.point_source = static_cast<std::uint16_t>(c->point_source.decompress(dec_[kPointSource], p.point_source));
  }
  if (present_[kGpsTime] && gps_changed) {
    decodeGpsTime(*c);
    p.gps_time = c->seq_time[c->seq_last];
  }
  pack(p, out);
  c->last_gps_changed = gps_changed;
  channel = current_;
}

void Point14Coder::decodeGpsTime(Channel14& c) {
  ArithmeticDecoder& d = dec_[kGpsTime];
  // A switch to another sequence is followed by that sequence's own code; the encoder never
  // switches twice in a row, so a few rounds are plenty (and garbage cannot loop forever).
  for (int round = 0; round < 4; ++round) {
    const std::uint32_t s = c.seq_last;
    auto startSequence = [&] {
      c.seq_next = (c.seq_next + 1) & 3;
      const auto high = static_cast<std::uint32_t>(
          c.gps.decompress(d, static_cast<std::int32_t>(c.seq_time[s] >> 32), 8));
      c.seq_time[c.seq_next] = (std::uint64_t(high) << 32) | d.readInt();
      c.seq_last = c.seq_next;
      c.seq_diff[c.seq_last] = 0;
      c.seq_extreme[c.seq_last] = 0;
    };
    if (c.seq_diff[s] == 0) {
      const std::uint32_t sym = d.decodeSymbol(c.gps_zero_diff);
      if (sym == 0) {  // a difference that fits 32 bits
        c.seq_diff[s] = c.gps.decompress(d, 0, 0);
        c.seq_time[s] = addSigned(c.seq_time[s], c.seq_diff[s]);
        c.seq_extreme[s] = 0;
        return;
      }
      if (sym == 1) {
        startSequence();
        return;
      }
      c.seq_last = (s + sym - 1) & 3;
      continue;
    }
    const std::uint32_t multi = d.decodeSymbol(c.gps_multi);
    if (multi == kMultiFull) {
      startSequence();
      return;
    }
    if (multi > kMultiFull) {
      c.seq_last = (s + multi - kMultiFull) & 3;
      continue;
    }
    std::int32_t diff;
    bool extreme = false;
    if (multi == 1) {
      diff = c.gps.decompress(d, c.seq_diff[s], 1);
      c.seq_time[s] = addSigned(c.seq_time[s], diff);
      c.seq_extreme[s] = 0;
      return;
    }
    if (multi == 0) {
      diff = c.gps.decompress(d, 0, 7);
      extreme = true;
    } else if (multi < static_cast<std::uint32_t>(kMultiMax)) {
      diff = c.gps.decompress(d, wrapMul(static_cast<std::int32_t>(multi), c.seq_diff[s]), multi < 10 ? 2 : 3);
    } else if (multi == static_cast<std::uint32_t>(kMultiMax)) {
      diff = c.gps.decompress(d, wrapMul(kMultiMax, c.seq_diff[s]), 4);
      extreme = true;
    } else {
      const std::int32_t negative = kMultiMax - static_cast<std::int32_t>(multi);  // -1 .. -10
      if (negative > kMultiMin) {
        diff = c.gps.decompress(d, wrapMul(negative, c.seq_diff[s]), 5);
      } else {
        diff = c.gps.decompress(d, wrapMul(kMultiMin, c.seq_diff[s]), 6);
        extreme = true;
      }
    }
    if (extreme && ++c.seq_extreme[s] > 3) {  // the spacing itself changed: adopt it
      c.seq_diff[s] = diff;
      c.seq_extreme[s] = 0;
    }
    c.seq_time[s] = addSigned(c.seq_time[s], diff);
    return;
  }
  throw ChunkError(0, "GPS time layer switches time sequences without end");
}

void Point14Coder::encode(const std::uint8_t* record, unsigned& channel) {
  const Point14 p = unpack(record);
  Channel14* c = channels_[current_].get();
  const std::uint32_t lpr = lastReturnContext(*c);
  // Changes are judged against the last point of the point's own channel (or, for a channel
  // not seen yet in this chunk, the last point, which that channel will start from).
  const Point14& base = (p.channel != current_ && channels_[p.channel]) ? channels_[p.channel]->last : c->last;

  const bool point_source_changed = p.point_source != base.point_source;
  const bool gps_changed = p.gps_time != base.gps_time;
  const bool scan_angle_changed = p.scan_angle != base.scan_angle;
  const std::uint32_t last_n = base.number_of_returns, last_r = base.return_number;
  const std::uint32_t n = p.number_of_returns, r = p.return_number;
  std::uint32_t changed = (p.channel != current_ ? 1u << 6 : 0u) | (point_source_changed ? 1u << 5 : 0u) |
                          (gps_changed ? 1u << 4 : 0u) | (scan_angle_changed ? 1u << 3 : 0u) |
                          (n != last_n ? 1u << 2 : 0u);
  if (r != last_r) changed |= r == (last_r + 1) % 16 ? 1u : (r == (last_r + 15) % 16 ? 2u : 3u);

  ArithmeticEncoder& xy = *enc_[kXY];
  xy.encodeSymbol(c->changed_values[lpr], changed);
  if (changed & (1u << 6)) {
    xy.encodeSymbol(c->scanner_channel, (p.channel + 4 - current_ - 1) % 4);
    if (!channels_[p.channel]) channels_[p.channel] = std::make_unique<Channel14>(c->last);
    current_ = p.channel;
    c = channels_[current_].get();
  }
  const Point14& last = c->last;
  if (changed & (1u << 2)) xy.encodeSymbol(lazyModel(c->number_of_returns[last_n], 16), n);
  if ((changed & 3u) == 3u) {
    if (gps_changed) {
      xy.encodeSymbol(lazyModel(c->return_number[last_r], 16), r);
    } else {
      xy.encodeSymbol(c->return_number_gps_same, (r + 16 - last_r - 2) % 16);
    }
  }
  const std::uint32_t m = kReturnMap6[n][r];
  const std::uint32_t level = returnLevel8(n, r);
  const std::uint32_t cpr = (r == 1 ? 1u : 0u) + (r >= n ? 2u : 0u);
  const std::uint32_t single = n == 1 ? 1u : 0u;
  const std::size_t median = (m << 1) | (gps_changed ? 1u : 0u);

  const std::int32_t dx = wrapAdd(p.x, -last.x);
  c->dx.compress(xy, c->x_median[median].get(), dx, single);
  c->x_median[median].add(dx);
  const std::int32_t dy = wrapAdd(p.y, -last.y);
  c->dy.compress(xy, c->y_median[median].get(), dy, single + kContext(c->dx.k(), 20));
  c->y_median[median].add(dy);

  const std::uint32_t kz = (c->dx.k() + c->dy.k()) / 2;
  c->z.compress(*enc_[kZ], c->last_z[level], p.z, single + kContext(kz, 18));
  c->last_z[level] = p.z;

  if (p.classification != last.classification) changed_[kClassification] = true;
  const std::uint32_t ccc = ((last.classification & 0x1F) << 1) + (cpr == 3 ? 1u : 0u);
  enc_[kClassification]->encodeSymbol(lazyModel(c->classification[ccc], 256), p.classification);

  if (p.flags != last.flags) changed_[kFlags] = true;
  enc_[kFlags]->encodeSymbol(lazyModel(c->flags[last.flags], 64), p.flags);

  if (p.intensity != last.intensity) changed_[kIntensity] = true;
  const std::size_t slot = (cpr << 1) | (gps_changed ? 1u : 0u);
  c->intensity.compress(*enc_[kIntensity], c->last_intensity[slot], p.intensity, cpr);
  c->last_intensity[slot] = p.intensity;

  if (scan_angle_changed) {
    changed_[kScanAngle] = true;
    c->scan_angle.compress(*enc_[kScanAngle], last.scan_angle, p.scan_angle, gps_changed ? 1u : 0u);
  }
  if (p.user_data != last.user_data) changed_[kUserData] = true;
  enc_[kUserData]->encodeSymbol(lazyModel(c->user_data[last.user_data / 4], 256), p.user_data);

  if (point_source_changed) {
    changed_[kPointSource] = true;
    c->point_source.compress(*enc_[kPointSource], last.point_source, p.point_source);
  }
  if (gps_changed) {
    changed_[kGpsTime] = true;
    encodeGpsTime(*c, p.gps_time);
  }
  c->last = p;
  c->last_gps_changed = gps_changed;
  channel = current_;
}

void Point14Coder::encodeGpsTime(Channel14& c, std::uint64_t time) {
  ArithmeticEncoder& e = *enc_[kGpsTime];
  auto fits32 = [](std::uint64_t a, std::uint64_t b, std::int32_t* out) {
    const auto diff = static_cast<std::int64_t>(a - b);
    *out = static_cast<std::int32_t>(diff);
    return diff == static_cast<std::int64_t>(*out);
  };
  for (;;) {  // at most one switch of sequence, then one more pass
    const std::uint32_t s = c.seq_last;
    std::int32_t diff = 0;
    if (fits32(time, c.seq_time[s], &diff)) {
      if (c.seq_diff[s] == 0) {
        e.encodeSymbol(c.gps_zero_diff, 0);
        c.gps.compress(e, 0, diff, 0);
        c.seq_diff[s] = diff;
        c.seq_extreme[s] = 0;
      } else {
        // How many times the last difference this one is, rounded as a float (as LASzip does).
        const float ratio = static_cast<float>(diff) / static_cast<float>(c.seq_diff[s]);
        std::int32_t multi;
        if (ratio >= 1.0e6f) {
          multi = kMultiMax;
        } else if (ratio <= -1.0e6f) {
          multi = kMultiMin;
        } else {
          multi = ratio >= 0 ? static_cast<std::int32_t>(ratio + 0.5f) : static_cast<std::int32_t>(ratio - 0.5f);
        }
        bool extreme = false;
        if (multi == 1) {
          e.encodeSymbol(c.gps_multi, 1);
          c.gps.compress(e, c.seq_diff[s], diff, 1);
          c.seq_extreme[s] = 0;
        } else if (multi > 0) {
          if (multi < kMultiMax) {
            e.encodeSymbol(c.gps_multi, static_cast<std::uint32_t>(multi));
            c.gps.compress(e, wrapMul(multi, c.seq_diff[s]), diff, multi < 10 ? 2 : 3);
          } else {
            e.encodeSymbol(c.gps_multi, kMultiMax);
            c.gps.compress(e, wrapMul(kMultiMax, c.seq_diff[s]), diff, 4);
            extreme = true;
          }
        } else if (multi < 0) {
          if (multi > kMultiMin) {
            e.encodeSymbol(c.gps_multi, static_cast<std::uint32_t>(kMultiMax - multi));
            c.gps.compress(e, wrapMul(multi, c.seq_diff[s]), diff, 5);
          } else {
            e.encodeSymbol(c.gps_multi, static_cast<std::uint32_t>(kMultiMax - kMultiMin));
            c.gps.compress(e, wrapMul(kMultiMin, c.seq_diff[s]), diff, 6);
            extreme = true;
          }
        } else {
          e.encodeSymbol(c.gps_multi, 0);
          c.gps.compress(e, 0, diff, 7);
          extreme = true;
        }
        if (extreme && ++c.seq_extreme[s] > 3) {
          c.seq_diff[s] = diff;
          c.seq_extreme[s] = 0;
        }
      }
      c.seq_time[s] = time;
      return;
    }
    // Too far from this sequence: maybe it continues one of the other three.
    bool switched = false;
    for (std::uint32_t i = 1; i < 4 && !switched; ++i) {
      std::int32_t other = 0;
      if (fits32(time, c.seq_time[(s + i) & 3], &other)) {
        if (c.seq_diff[s] == 0) {
          e.encodeSymbol(c.gps_zero_diff, i + 1);
        } else {
          e.encodeSymbol(c.gps_multi, kMultiFull + i);
        }
        c.seq_last = (s + i) & 3;
        switched = true;
      }
    }
    if (switched) continue;
    // A new sequence: its upper 32 bits predicted from this one's, the lower 32 raw.
    if (c.seq_diff[s] == 0) {
      e.encodeSymbol(c.gps_zero_diff, 1);
    } else {
      e.encodeSymbol(c.gps_multi, kMultiFull);
    }
    c.gps.compress(e, static_cast<std::int32_t>(c.seq_time[s] >> 32), static_cast<std::int32_t>(time >> 32), 8);
    e.writeInt(static_cast<std::uint32_t>(time));
    c.seq_next = (c.seq_next + 1) & 3;
    c.seq_last = c.seq_next;
    c.seq_diff[c.seq_last] = 0;
    c.seq_extreme[c.seq_last] = 0;
    c.seq_time[c.seq_last] = time;
    return;
  }
}

}  // namespace

std::unique_ptr<LayeredItemCoder> makePoint14Coder() { return std::make_unique<Point14Coder>(); }

}  // namespace mapstation::io::detail::laz
