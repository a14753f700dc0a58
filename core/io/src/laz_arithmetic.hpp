#pragma once
// The entropy coder of LAZ (the LASzip compressed LAS format): a 32-bit range coder with
// adaptive bit and multi-symbol models, raw bits, and the "integer compressor" that codes the
// difference between a predicted and a real integer as a bit-length class (a symbol) plus the low
// bits. Point formats 0-3 (items point10/gpstime11/rgb12/byte v2, one stream per chunk) and 6-8
// (point14/rgb14/nir14/byte14 v3, one stream per layer) both use it. Written from the published
// descriptions of the LAZ format, in our own structure.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace mapstation::io::detail::laz {

// An adaptive binary model.
class BitModel {
 public:
  BitModel();
  void reset();

 private:
  friend class ArithmeticDecoder;
  friend class ArithmeticEncoder;
  void update();
  std::uint32_t update_cycle_ = 0, bits_until_update_ = 0;
  std::uint32_t bit_0_prob_ = 0, bit_0_count_ = 0, bit_count_ = 0;
};

// An adaptive model over `symbols` symbols (2..2048).
class SymbolModel {
 public:
  explicit SymbolModel(std::uint32_t symbols);
  void reset();
  std::uint32_t symbols() const { return symbols_; }

 private:
  friend class ArithmeticDecoder;
  friend class ArithmeticEncoder;
  void update();
  std::uint32_t symbols_ = 0, last_symbol_ = 0, table_size_ = 0, table_shift_ = 0;
  std::uint32_t total_count_ = 0, update_cycle_ = 0, symbols_until_update_ = 0;
  std::vector<std::uint32_t> distribution_, symbol_count_, decoder_table_;
};

// Decodes from a byte range it never reads beyond: past the end it reads zeros and remembers it,
// so a truncated chunk is reported (overran()) instead of read out of bounds.
class ArithmeticDecoder {
 public:
  ArithmeticDecoder() = default;
  // Reads the first 4 bytes (the initial code value).
  ArithmeticDecoder(const std::uint8_t* data, std::size_t size);
  void start(const std::uint8_t* data, std::size_t size);

  std::uint32_t decodeBit(BitModel& model);
  std::uint32_t decodeSymbol(SymbolModel& model);
  std::uint32_t readBits(std::uint32_t bits);  // 1..32 raw bits
  std::uint8_t readByte();
  std::uint16_t readShort();
  std::uint32_t readInt();
  std::uint64_t readInt64();

  bool overran() const { return overran_; }
  std::size_t bytesConsumed() const { return position_; }

 private:
  std::uint8_t nextByte();
  void renormalize();
  const std::uint8_t* data_ = nullptr;
  std::size_t size_ = 0, position_ = 0;
  std::uint32_t value_ = 0, length_ = 0;
  bool overran_ = false;
};

class ArithmeticEncoder {
 public:
  ArithmeticEncoder();
  void encodeBit(BitModel& model, std::uint32_t bit);
  void encodeSymbol(SymbolModel& model, std::uint32_t symbol);
  void writeBits(std::uint32_t bits, std::uint32_t value);  // 1..32 raw bits
  void writeByte(std::uint8_t value);
  void writeShort(std::uint16_t value);
  void writeInt(std::uint32_t value);
  void writeInt64(std::uint64_t value);
  // Flushes and returns the coded bytes; the encoder is done after this.
  std::string finish();

 private:
  void propagateCarry();
  void renormalize();
  std::string out_;
  std::uint32_t base_ = 0, length_ = 0;
};

// Codes integer `real` given a prediction `pred`, in one of `contexts` contexts: the corrector
// real - pred (wrapped into `bits` bits, or into `range`) is sent as its bit-length k (a symbol)
// plus k low bits (the top `bits_high` of them through a symbol model, the rest raw).
class IntegerCompressor {
 public:
  IntegerCompressor(std::uint32_t bits = 16, std::uint32_t contexts = 1, std::uint32_t bits_high = 8,
                    std::uint32_t range = 0);
  void reset();  // fresh models (start of a chunk)
  void compress(ArithmeticEncoder& enc, std::int32_t pred, std::int32_t real, std::uint32_t context = 0);
  std::int32_t decompress(ArithmeticDecoder& dec, std::int32_t pred, std::uint32_t context = 0);
  // The bit length k of the last corrector coded (other predictions use it as context).
  std::uint32_t k() const { return k_; }

 private:
  // The layout below is the implementation's to change.
  std::uint32_t bits_, contexts_, bits_high_, range_;
  std::uint32_t corr_bits_ = 0, corr_range_ = 0;
  std::int32_t corr_min_ = 0, corr_max_ = 0;
  std::uint32_t k_ = 0;
  std::vector<SymbolModel> k_models_;
  BitModel corrector0_;
  std::vector<SymbolModel> corrector_models_;
};


// ---- the decoder's hot path, inline (every item decodes through it) ----------------------------

namespace detail_coder {
constexpr std::uint32_t kMinLength = 0x01000000u;  // renormalise below this
constexpr std::uint32_t kBitShift = 13;             // bit model probability precision
constexpr std::uint32_t kSymbolShift = 15;          // symbol model distribution precision
}  // namespace detail_coder

inline std::uint8_t ArithmeticDecoder::nextByte() {
  if (position_ >= size_) {
    overran_ = true;
    return 0;
  }
  return data_[position_++];
}

inline void ArithmeticDecoder::renormalize() {
  do {
    value_ = (value_ << 8) | nextByte();
    length_ <<= 8;
  } while (length_ < detail_coder::kMinLength);
}

inline std::uint32_t ArithmeticDecoder::decodeBit(BitModel& model) {
  const std::uint32_t x = model.bit_0_prob_ * (length_ >> detail_coder::kBitShift);
  const std::uint32_t bit = value_ >= x ? 1u : 0u;
  if (bit == 0) {
    length_ = x;
    ++model.bit_0_count_;
  } else {
    value_ -= x;
    length_ -= x;
  }
  if (length_ < detail_coder::kMinLength) renormalize();
  if (--model.bits_until_update_ == 0) model.update();
  return bit;
}

inline std::uint32_t ArithmeticDecoder::decodeSymbol(SymbolModel& model) {
  std::uint32_t symbol = 0, x = 0, y = length_;
  length_ >>= detail_coder::kSymbolShift;
  if (model.table_size_ != 0) {
    // The table narrows the search to a few symbols, then bisection finds the one whose
    // interval holds the code value.
    const std::uint32_t scaled = value_ / length_;
    std::uint32_t t = scaled >> model.table_shift_;
    if (t > model.table_size_) t = model.table_size_;  // only a corrupt stream gets here
    symbol = model.decoder_table_[t];
    std::uint32_t n = model.decoder_table_[t + 1] + 1;
    while (n > symbol + 1) {
      const std::uint32_t k = (symbol + n) >> 1;
      if (model.distribution_[k] > scaled) n = k; else symbol = k;
    }
    x = model.distribution_[symbol] * length_;
    if (symbol != model.last_symbol_) y = model.distribution_[symbol + 1] * length_;
  } else {
    std::uint32_t n = model.symbols_;
    std::uint32_t k = n >> 1;
    do {
      const std::uint32_t z = length_ * model.distribution_[k];
      if (z > value_) {
        n = k;
        y = z;
      } else {
        symbol = k;
        x = z;
      }
    } while ((k = (symbol + n) >> 1) != symbol);
  }
  value_ -= x;
  length_ = y - x;
  if (length_ < detail_coder::kMinLength) renormalize();
  ++model.symbol_count_[symbol];
  if (--model.symbols_until_update_ == 0) model.update();
  return symbol;
}

inline std::uint32_t ArithmeticDecoder::readBits(std::uint32_t bits) {
  if (bits > 19) {  // too many for one division at this precision: the low 16 first
    const std::uint32_t low = readShort();
    const std::uint32_t high = readBits(bits - 16);
    return (high << 16) | low;
  }
  length_ >>= bits;
  const std::uint32_t value = value_ / length_;
  value_ -= length_ * value;
  if (length_ < detail_coder::kMinLength) renormalize();
  return value;
}

}  // namespace mapstation::io::detail::laz
