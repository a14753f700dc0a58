// The rgb14 and rgbnir14 items (compressor version 3): red, green, blue (and near infrared) as
// 16-bit values, coded byte by byte against the last colour of the same scanner channel. One
// symbol says which bytes changed and whether the point is grey (all three equal); green and
// blue are predicted from how much red changed. RGB is one layer, NIR (format 8) another.
#include "laz_chunk_codec.hpp"
#include "laz_layered_items.hpp"
#include "little_endian.hpp"

namespace mapstation::io::detail::laz {
namespace {

struct ColourChannel {
  std::array<std::uint16_t, 4> last{};  // R, G, B, NIR
  SymbolModel rgb_used{128}, nir_used{4};
  std::vector<SymbolModel> rgb_diff, nir_diff;  // 6 (R lo, R hi, G lo, G hi, B lo, B hi), 2
  explicit ColourChannel(const std::array<std::uint16_t, 4>& from) : last(from) {
    rgb_diff.reserve(6);
    for (int i = 0; i < 6; ++i) rgb_diff.emplace_back(256);
    nir_diff.reserve(2);
    for (int i = 0; i < 2; ++i) nir_diff.emplace_back(256);
  }
};

int lo(std::uint16_t v) { return v & 0xFF; }
int hi(std::uint16_t v) { return v >> 8; }

// Which bytes differ from `last` (bits 0-5: R lo/hi, G lo/hi, B lo/hi) and bit 6: not grey.
std::uint32_t changedBytes(const std::array<std::uint16_t, 4>& last, const std::array<std::uint16_t, 4>& c) {
  std::uint32_t sym = 0;
  for (int i = 0; i < 3; ++i) {
    if (lo(last[i]) != lo(c[i])) sym |= 1u << (2 * i);
    if (hi(last[i]) != hi(c[i])) sym |= 1u << (2 * i + 1);
  }
  if (c[0] != c[1] || c[0] != c[2]) sym |= 1u << 6;
  return sym;
}

class Rgb14Coder final : public LayeredItemCoder {
 public:
  explicit Rgb14Coder(bool with_nir) : nir_(with_nir) {}
  std::size_t layerCount() const override { return nir_ ? 2 : 1; }
  const char* layerName(std::size_t layer) const override { return layer == 0 ? "RGB" : "NIR"; }

  void beginDecode(const std::uint8_t* first, const LayerBytes* layers, unsigned& channel) override {
    for (std::size_t i = 0; i < layerCount(); ++i) {
      present_[i] = layers[i].size > 0;
      if (present_[i]) dec_[i].start(layers[i].data, layers[i].size);
    }
    start(first, channel);
  }
  void decode(std::uint8_t* out, unsigned& channel) override;
  int overranLayer() const override {
    for (std::size_t i = 0; i < layerCount(); ++i) {
      if (present_[i] && dec_[i].overran()) return static_cast<int>(i);
    }
    return -1;
  }

  void beginEncode(const std::uint8_t* first, unsigned& channel) override {
    for (auto& e : enc_) e = std::make_unique<ArithmeticEncoder>();
    changed_.fill(false);
    start(first, channel);
  }
  void encode(const std::uint8_t* record, unsigned& channel) override;
  std::vector<std::string> finishEncode() override {
    std::vector<std::string> layers(layerCount());
    for (std::size_t i = 0; i < layerCount(); ++i) {
      std::string bytes = enc_[i]->finish();
      if (changed_[i]) layers[i] = std::move(bytes);
    }
    return layers;
  }

 private:
  std::array<std::uint16_t, 4> unpack(const std::uint8_t* r) const {
    std::array<std::uint16_t, 4> c{};
    for (std::size_t i = 0; i < (nir_ ? 4u : 3u); ++i) c[i] = loadLittleEndian<std::uint16_t>(r + 2 * i);
    return c;
  }
  void start(const std::uint8_t* first, unsigned channel) {
    for (auto& c : channels_) c.reset();
    current_ = channel & 3;
    channels_[current_] = std::make_unique<ColourChannel>(unpack(first));
  }
  // Switches to the context laz_layered.cpp hands over and returns the colour to predict from and
  // update. A channel new in this chunk starts from the colour the previous channel had last.
  // On a switch to a channel seen before, LASzip (and so every LAZ file) keeps predicting this
  // one point from, and storing it into, the previous channel's colour, while using the new
  // channel's models; we do the same, or our streams would not match theirs.
  std::array<std::uint16_t, 4>& follow(unsigned channel) {
    channel &= 3;
    ColourChannel* last_owner = channels_[current_].get();
    if (channel != current_) {
      current_ = channel;
      if (!channels_[channel]) {
        channels_[channel] = std::make_unique<ColourChannel>(last_owner->last);
        last_owner = channels_[channel].get();
      }
    }
    return last_owner->last;
  }

  bool nir_;
  std::array<std::unique_ptr<ColourChannel>, 4> channels_;
  unsigned current_ = 0;
  std::array<ArithmeticDecoder, 2> dec_;
  std::array<bool, 2> present_{};
  std::array<std::unique_ptr<ArithmeticEncoder>, 2> enc_;
  std::array<bool, 2> changed_{};
};

void Rgb14Coder::decode(std::uint8_t* out, unsigned& channel) {
  std::array<std::uint16_t, 4>& last = follow(channel);
  ColourChannel& ch = *channels_[current_];
  if (present_[0]) {
    ArithmeticDecoder& d = dec_[0];
    const std::uint32_t sym = d.decodeSymbol(ch.rgb_used);
    auto byteOf = [&](std::uint32_t bit, int model, int predicted) {
      return (sym & (1u << bit)) ? foldByte(static_cast<int>(d.decodeSymbol(ch.rgb_diff[model])) + predicted)
                                 : predicted;
    };
    const int r_lo = byteOf(0, 0, lo(last[0]));
    const int r_hi = byteOf(1, 1, hi(last[0]));
    std::array<std::uint16_t, 4> c = last;
    c[0] = static_cast<std::uint16_t>(r_lo | (r_hi << 8));
    if (sym & (1u << 6)) {
      // Green moves as red did; blue as the mean of red's and green's moves.
      int diff = r_lo - lo(last[0]);
      const int g_lo = (sym & (1u << 2)) ? byteOf(2, 2, clampByte(diff + lo(last[1]))) : lo(last[1]);
      int b_lo = lo(last[2]);
      if (sym & (1u << 4)) {
        diff = (diff + g_lo - lo(last[1])) / 2;
        b_lo = byteOf(4, 4, clampByte(diff + lo(last[2])));
      }
      diff = r_hi - hi(last[0]);
      const int g_hi = (sym & (1u << 3)) ? byteOf(3, 3, clampByte(diff + hi(last[1]))) : hi(last[1]);
      int b_hi = hi(last[2]);
      if (sym & (1u << 5)) {
        diff = (diff + g_hi - hi(last[1])) / 2;
        b_hi = byteOf(5, 5, clampByte(diff + hi(last[2])));
      }
      c[1] = static_cast<std::uint16_t>(g_lo | (g_hi << 8));
      c[2] = static_cast<std::uint16_t>(b_lo | (b_hi << 8));
    } else {
      c[1] = c[2] = c[0];
    }
    last[0] = c[0], last[1] = c[1], last[2] = c[2];
  }
  if (nir_ && present_[1]) {
    ArithmeticDecoder& d = dec_[1];
    const std::uint32_t sym = d.decodeSymbol(ch.nir_used);
    int n_lo = lo(last[3]), n_hi = hi(last[3]);
    if (sym & 1u) n_lo = foldByte(static_cast<int>(d.decodeSymbol(ch.nir_diff[0])) + n_lo);
    if (sym & 2u) n_hi = foldByte(static_cast<int>(d.decodeSymbol(ch.nir_diff[1])) + n_hi);
    last[3] = static_cast<std::uint16_t>(n_lo | (n_hi << 8));
  }
  for (std::size_t i = 0; i < (nir_ ? 4u : 3u); ++i) storeLittleEndian<std::uint16_t>(out + 2 * i, last[i]);
}

void Rgb14Coder::encode(const std::uint8_t* record, unsigned& channel) {
  std::array<std::uint16_t, 4>& last = follow(channel);
  ColourChannel& ch = *channels_[current_];
  const std::array<std::uint16_t, 4> c = unpack(record);
  ArithmeticEncoder& e = *enc_[0];
  const std::uint32_t sym = changedBytes(last, c);
  e.encodeSymbol(ch.rgb_used, sym);
  int diff_lo = 0, diff_hi = 0;
  if (sym & 1u) {
    diff_lo = lo(c[0]) - lo(last[0]);
    e.encodeSymbol(ch.rgb_diff[0], foldByte(diff_lo));
  }
  if (sym & 2u) {
    diff_hi = hi(c[0]) - hi(last[0]);
    e.encodeSymbol(ch.rgb_diff[1], foldByte(diff_hi));
  }
  if (sym & (1u << 6)) {
    if (sym & (1u << 2)) {
      e.encodeSymbol(ch.rgb_diff[2], foldByte(lo(c[1]) - clampByte(diff_lo + lo(last[1]))));
    }
    if (sym & (1u << 4)) {
      diff_lo = (diff_lo + lo(c[1]) - lo(last[1])) / 2;
      e.encodeSymbol(ch.rgb_diff[4], foldByte(lo(c[2]) - clampByte(diff_lo + lo(last[2]))));
    }
    if (sym & (1u << 3)) {
      e.encodeSymbol(ch.rgb_diff[3], foldByte(hi(c[1]) - clampByte(diff_hi + hi(last[1]))));
    }
    if (sym & (1u << 5)) {
      diff_hi = (diff_hi + hi(c[1]) - hi(last[1])) / 2;
      e.encodeSymbol(ch.rgb_diff[5], foldByte(hi(c[2]) - clampByte(diff_hi + hi(last[2]))));
    }
  }
  if (sym != 0) changed_[0] = true;
  if (nir_) {
    ArithmeticEncoder& n = *enc_[1];
    const std::uint32_t nsym = (lo(c[3]) != lo(last[3]) ? 1u : 0u) | (hi(c[3]) != hi(last[3]) ? 2u : 0u);
    n.encodeSymbol(ch.nir_used, nsym);
    if (nsym & 1u) n.encodeSymbol(ch.nir_diff[0], foldByte(lo(c[3]) - lo(last[3])));
    if (nsym & 2u) n.encodeSymbol(ch.nir_diff[1], foldByte(hi(c[3]) - hi(last[3])));
    if (nsym != 0) changed_[1] = true;
  }
  last = c;
}

}  // namespace

std::unique_ptr<LayeredItemCoder> makeRgb14Coder(bool with_nir) { return std::make_unique<Rgb14Coder>(with_nir); }

}  // namespace mapstation::io::detail::laz
