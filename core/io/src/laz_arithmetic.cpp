// The LAZ range coder (see laz_arithmetic.hpp). Constants and update rules follow the published
// LASzip coder exactly, since a decoder has to stay in step with whatever encoder wrote the file:
// the interval is 32 bits wide and renormalised a byte at a time once it drops below 2^24; bit
// probabilities have 13 bits of precision and symbol distributions 15.
#include "laz_arithmetic.hpp"

#include <stdexcept>

namespace mapstation::io::detail::laz {
namespace {

constexpr std::uint32_t kMinLength = 0x01000000u;  // renormalise below this
constexpr std::uint32_t kMaxLength = 0xFFFFFFFFu;
constexpr std::uint32_t kBitShift = 13;             // bit model probability precision
constexpr std::uint32_t kBitMaxCount = 1u << kBitShift;
constexpr std::uint32_t kSymbolShift = 15;          // symbol model distribution precision
constexpr std::uint32_t kSymbolMaxCount = 1u << kSymbolShift;

}  // namespace

// ---- BitModel ----------------------------------------------------------------------------------

BitModel::BitModel() { reset(); }

void BitModel::reset() {
  // Equal odds to start with, adapted every 4 bits at first and every 64 at most.
  bit_0_count_ = 1;
  bit_count_ = 2;
  bit_0_prob_ = 1u << (kBitShift - 1);
  update_cycle_ = bits_until_update_ = 4;
}

void BitModel::update() {
  bit_count_ += update_cycle_;
  if (bit_count_ > kBitMaxCount) {  // halve the counts, keeping both symbols possible
    bit_count_ = (bit_count_ + 1) >> 1;
    bit_0_count_ = (bit_0_count_ + 1) >> 1;
    if (bit_0_count_ == bit_count_) ++bit_count_;
  }
  const std::uint32_t scale = 0x80000000u / bit_count_;
  bit_0_prob_ = (bit_0_count_ * scale) >> (31 - kBitShift);
  update_cycle_ = (5 * update_cycle_) >> 2;
  if (update_cycle_ > 64) update_cycle_ = 64;
  bits_until_update_ = update_cycle_;
}

// ---- SymbolModel -------------------------------------------------------------------------------

SymbolModel::SymbolModel(std::uint32_t symbols) : symbols_(symbols) {
  if (symbols < 2 || symbols > 2048) throw std::invalid_argument("LAZ symbol model: 2..2048 symbols");
  last_symbol_ = symbols - 1;
  distribution_.assign(symbols, 0);
  symbol_count_.assign(symbols, 0);
  if (symbols > 16) {
    // A lookup table from the top bits of the scaled code value to a first guess of the symbol;
    // it only speeds the search up (the symbol found is the same as by bisection).
    std::uint32_t table_bits = 3;
    while (symbols > (1u << (table_bits + 2))) ++table_bits;
    table_size_ = 1u << table_bits;
    table_shift_ = kSymbolShift - table_bits;
    decoder_table_.assign(table_size_ + 2, 0);
  }
  reset();
}

void SymbolModel::reset() {
  total_count_ = 0;
  update_cycle_ = symbols_;
  for (auto& count : symbol_count_) count = 1;
  update();
  symbols_until_update_ = update_cycle_ = (symbols_ + 6) >> 1;
}

void SymbolModel::update() {
  total_count_ += update_cycle_;
  if (total_count_ > kSymbolMaxCount) {
    total_count_ = 0;
    for (auto& count : symbol_count_) {
      count = (count + 1) >> 1;
      total_count_ += count;
    }
  }
  const std::uint32_t scale = 0x80000000u / total_count_;
  std::uint32_t sum = 0;
  if (table_size_ == 0) {
    for (std::uint32_t k = 0; k < symbols_; ++k) {
      distribution_[k] = (scale * sum) >> (31 - kSymbolShift);
      sum += symbol_count_[k];
    }
  } else {
    std::uint32_t s = 0;
    for (std::uint32_t k = 0; k < symbols_; ++k) {
      distribution_[k] = (scale * sum) >> (31 - kSymbolShift);
      sum += symbol_count_[k];
      const std::uint32_t w = distribution_[k] >> table_shift_;
      while (s < w) decoder_table_[++s] = k - 1;
    }
    decoder_table_[0] = 0;
    while (s <= table_size_) decoder_table_[++s] = symbols_ - 1;
  }
  update_cycle_ = (5 * update_cycle_) >> 2;
  const std::uint32_t max_cycle = (symbols_ + 6) << 3;
  if (update_cycle_ > max_cycle) update_cycle_ = max_cycle;
  symbols_until_update_ = update_cycle_;
}

// ---- ArithmeticDecoder -------------------------------------------------------------------------

ArithmeticDecoder::ArithmeticDecoder(const std::uint8_t* data, std::size_t size) { start(data, size); }

void ArithmeticDecoder::start(const std::uint8_t* data, std::size_t size) {
  data_ = data;
  size_ = size;
  position_ = 0;
  overran_ = false;
  value_ = 0;
  for (int i = 0; i < 4; ++i) value_ = (value_ << 8) | nextByte();
  length_ = kMaxLength;
}

std::uint8_t ArithmeticDecoder::readByte() {
  length_ >>= 8;
  const std::uint32_t value = value_ / length_;
  value_ -= length_ * value;
  if (length_ < kMinLength) renormalize();
  return static_cast<std::uint8_t>(value);
}

std::uint16_t ArithmeticDecoder::readShort() {
  length_ >>= 16;
  const std::uint32_t value = value_ / length_;
  value_ -= length_ * value;
  if (length_ < kMinLength) renormalize();
  return static_cast<std::uint16_t>(value);
}

std::uint32_t ArithmeticDecoder::readInt() {
  const std::uint32_t low = readShort();
  const std::uint32_t high = readShort();
  return (high << 16) | low;
}

std::uint64_t ArithmeticDecoder::readInt64() {
  const std::uint64_t low = readInt();
  const std::uint64_t high = readInt();
  return (high << 32) | low;
}

// ---- ArithmeticEncoder -------------------------------------------------------------------------

ArithmeticEncoder::ArithmeticEncoder() : base_(0), length_(kMaxLength) { out_.reserve(1 << 16); }

void ArithmeticEncoder::propagateCarry() {
  // base wrapped past 2^32: add one to the bytes already written (…FF FF → …00 00 with a carry).
  for (std::size_t i = out_.size(); i-- > 0;) {
    auto& byte = reinterpret_cast<unsigned char&>(out_[i]);
    if (byte == 0xFF) {
      byte = 0;
    } else {
      ++byte;
      return;
    }
  }
}

void ArithmeticEncoder::renormalize() {
  do {
    out_.push_back(static_cast<char>(base_ >> 24));
    base_ <<= 8;
    length_ <<= 8;
  } while (length_ < kMinLength);
}

void ArithmeticEncoder::encodeBit(BitModel& model, std::uint32_t bit) {
  const std::uint32_t x = model.bit_0_prob_ * (length_ >> kBitShift);
  if (bit == 0) {
    length_ = x;
    ++model.bit_0_count_;
  } else {
    const std::uint32_t before = base_;
    base_ += x;
    length_ -= x;
    if (before > base_) propagateCarry();
  }
  if (length_ < kMinLength) renormalize();
  if (--model.bits_until_update_ == 0) model.update();
}

void ArithmeticEncoder::encodeSymbol(SymbolModel& model, std::uint32_t symbol) {
  const std::uint32_t before = base_;
  if (symbol == model.last_symbol_) {
    const std::uint32_t x = model.distribution_[symbol] * (length_ >> kSymbolShift);
    base_ += x;
    length_ -= x;
  } else {
    length_ >>= kSymbolShift;
    const std::uint32_t x = model.distribution_[symbol] * length_;
    base_ += x;
    length_ = model.distribution_[symbol + 1] * length_ - x;
  }
  if (before > base_) propagateCarry();
  if (length_ < kMinLength) renormalize();
  ++model.symbol_count_[symbol];
  if (--model.symbols_until_update_ == 0) model.update();
}

void ArithmeticEncoder::writeBits(std::uint32_t bits, std::uint32_t value) {
  if (bits > 19) {
    writeShort(static_cast<std::uint16_t>(value & 0xFFFFu));
    value >>= 16;
    bits -= 16;
  }
  const std::uint32_t before = base_;
  length_ >>= bits;
  base_ += value * length_;
  if (before > base_) propagateCarry();
  if (length_ < kMinLength) renormalize();
}

void ArithmeticEncoder::writeByte(std::uint8_t value) { writeBits(8, value); }
void ArithmeticEncoder::writeShort(std::uint16_t value) { writeBits(16, value); }

void ArithmeticEncoder::writeInt(std::uint32_t value) {
  writeShort(static_cast<std::uint16_t>(value & 0xFFFFu));
  writeShort(static_cast<std::uint16_t>(value >> 16));
}

void ArithmeticEncoder::writeInt64(std::uint64_t value) {
  writeInt(static_cast<std::uint32_t>(value & 0xFFFFFFFFu));
  writeInt(static_cast<std::uint32_t>(value >> 32));
}

std::string ArithmeticEncoder::finish() {
  // Pick a final value inside the interval with as few bytes as possible, then pad so the
  // decoder's 4-byte look-ahead ends exactly at the end of the stream.
  const std::uint32_t before = base_;
  bool another_byte = true;
  if (length_ > 2 * kMinLength) {
    base_ += kMinLength;
    length_ = kMinLength >> 1;
  } else {
    base_ += kMinLength >> 1;
    length_ = kMinLength >> 9;
    another_byte = false;
  }
  if (before > base_) propagateCarry();
  renormalize();
  out_.push_back(0);
  out_.push_back(0);
  if (another_byte) out_.push_back(0);
  return std::move(out_);
}

// ---- IntegerCompressor -------------------------------------------------------------------------

IntegerCompressor::IntegerCompressor(std::uint32_t bits, std::uint32_t contexts, std::uint32_t bits_high,
                                     std::uint32_t range)
    : bits_(bits), contexts_(contexts), bits_high_(bits_high), range_(range) {
  if (range != 0) {  // correctors wrap into [min, min + range)
    corr_bits_ = 0;
    corr_range_ = range;
    while (range != 0) {
      range >>= 1;
      ++corr_bits_;
    }
    if (corr_range_ == (1u << (corr_bits_ - 1))) --corr_bits_;
    corr_min_ = -static_cast<std::int32_t>(corr_range_ / 2);
    corr_max_ = static_cast<std::int32_t>(static_cast<std::uint32_t>(corr_min_) + corr_range_ - 1);
  } else if (bits != 0 && bits < 32) {
    corr_bits_ = bits;
    corr_range_ = 1u << bits;
    corr_min_ = -static_cast<std::int32_t>(corr_range_ / 2);
    corr_max_ = static_cast<std::int32_t>(static_cast<std::uint32_t>(corr_min_) + corr_range_ - 1);
  } else {
    corr_bits_ = 32;
    corr_range_ = 0;
    corr_min_ = INT32_MIN;
    corr_max_ = INT32_MAX;
  }
  if (contexts_ == 0) contexts_ = 1;
  k_models_.reserve(contexts_);
  for (std::uint32_t i = 0; i < contexts_; ++i) k_models_.emplace_back(corr_bits_ + 1);
  // corrector_models_[i - 1] codes correctors of bit length i (1..corr_bits); the longer ones send
  // only their top bits_high bits through a model.
  corrector_models_.reserve(corr_bits_);
  for (std::uint32_t i = 1; i <= corr_bits_; ++i) {
    corrector_models_.emplace_back(i <= bits_high_ ? (1u << i) : (1u << bits_high_));
  }
}

void IntegerCompressor::reset() {
  for (auto& model : k_models_) model.reset();
  corrector0_.reset();
  for (auto& model : corrector_models_) model.reset();
  k_ = 0;
}

void IntegerCompressor::compress(ArithmeticEncoder& enc, std::int32_t pred, std::int32_t real,
                                 std::uint32_t context) {
  // Wrapping arithmetic in uint32: the corrector is real - pred folded into [corr_min, corr_max].
  std::int32_t c = static_cast<std::int32_t>(static_cast<std::uint32_t>(real) - static_cast<std::uint32_t>(pred));
  if (c < corr_min_) {
    c = static_cast<std::int32_t>(static_cast<std::uint32_t>(c) + corr_range_);
  } else if (c > corr_max_) {
    c = static_cast<std::int32_t>(static_cast<std::uint32_t>(c) - corr_range_);
  }
  // k = bit length of |c| (c - 1 for positive c, so 1 and 0 are both k = 0, sent as a bit).
  std::uint32_t magnitude = c <= 0 ? 0u - static_cast<std::uint32_t>(c) : static_cast<std::uint32_t>(c) - 1u;
  std::uint32_t k = 0;
  while (magnitude != 0) {
    magnitude >>= 1;
    ++k;
  }
  k_ = k;
  enc.encodeSymbol(k_models_[context], k);
  if (k == 0) {
    enc.encodeBit(corrector0_, static_cast<std::uint32_t>(c));
    return;
  }
  if (k >= 32) return;  // only corr_min itself has k = 32
  // Map the correctors of length k ([-(2^k - 1), -2^(k-1)] and [2^(k-1) + 1, 2^k]) onto 0..2^k - 1.
  std::uint32_t u = c < 0 ? static_cast<std::uint32_t>(c) + ((1u << k) - 1u) : static_cast<std::uint32_t>(c) - 1u;
  if (k <= bits_high_) {
    enc.encodeSymbol(corrector_models_[k - 1], u);
  } else {
    const std::uint32_t low_bits = k - bits_high_;
    enc.encodeSymbol(corrector_models_[k - 1], u >> low_bits);
    enc.writeBits(low_bits, u & ((1u << low_bits) - 1u));
  }
}

std::int32_t IntegerCompressor::decompress(ArithmeticDecoder& dec, std::int32_t pred, std::uint32_t context) {
  const std::uint32_t k = dec.decodeSymbol(k_models_[context]);
  k_ = k;
  std::int32_t c;
  if (k == 0) {
    c = static_cast<std::int32_t>(dec.decodeBit(corrector0_));
  } else if (k < 32) {
    std::uint32_t u;
    if (k <= bits_high_) {
      u = dec.decodeSymbol(corrector_models_[k - 1]);
    } else {
      const std::uint32_t low_bits = k - bits_high_;
      u = dec.decodeSymbol(corrector_models_[k - 1]);
      u = (u << low_bits) | dec.readBits(low_bits);
    }
    if (u >= (1u << (k - 1))) {
      c = static_cast<std::int32_t>(u + 1u);
    } else {
      c = static_cast<std::int32_t>(u - ((1u << k) - 1u));
    }
  } else {
    c = corr_min_;
  }
  std::int32_t real = static_cast<std::int32_t>(static_cast<std::uint32_t>(pred) + static_cast<std::uint32_t>(c));
  if (real < 0) {
    real = static_cast<std::int32_t>(static_cast<std::uint32_t>(real) + corr_range_);
  } else if (static_cast<std::uint32_t>(real) >= corr_range_) {
    real = static_cast<std::int32_t>(static_cast<std::uint32_t>(real) - corr_range_);
  }
  return real;
}

}  // namespace mapstation::io::detail::laz
