// The LAZ range coder (core/io/src/laz_arithmetic.cpp): random mixes of bits, symbols, raw bits
// and integers round-trip, and a decoder given too few bytes says so instead of reading beyond.
#include <gtest/gtest.h>

#include <random>
#include <variant>
#include <vector>

#include "laz_arithmetic.hpp"

namespace mapstation::io::detail::laz {
namespace {

struct Op {
  int kind;  // 0 bit, 1 symbol, 2 raw bits, 3 byte, 4 short, 5 int, 6 int64, 7 integer
  std::uint32_t model;
  std::uint64_t value;
  std::uint32_t bits;
  std::int32_t pred;
};

TEST(LazArithmetic, RandomSequencesRoundTrip) {
  for (std::uint32_t seed = 1; seed <= 12; ++seed) {
    std::mt19937_64 rng(seed);
    const std::vector<std::uint32_t> symbol_counts = {2, 3, 16, 17, 64, 256, 2048};
    std::vector<Op> ops;
    const int n = 20000;
    for (int i = 0; i < n; ++i) {
      Op op{};
      op.kind = static_cast<int>(rng() % 8);
      switch (op.kind) {
        case 0: op.model = static_cast<std::uint32_t>(rng() % 3); op.value = (rng() % 10) < 2 ? 1 : 0; break;
        case 1: {
          op.model = static_cast<std::uint32_t>(rng() % symbol_counts.size());
          const std::uint32_t s = symbol_counts[op.model];
          // Skewed towards small symbols, like real data.
          op.value = std::min<std::uint64_t>(s - 1, (rng() % s) >> (rng() % 4));
          break;
        }
        case 2: op.bits = 1 + static_cast<std::uint32_t>(rng() % 32);
                op.value = rng() & (op.bits == 32 ? 0xFFFFFFFFull : ((1ull << op.bits) - 1)); break;
        case 3: op.value = rng() & 0xFF; break;
        case 4: op.value = rng() & 0xFFFF; break;
        case 5: op.value = rng() & 0xFFFFFFFF; break;
        case 6: op.value = rng(); break;
        default: {
          op.model = static_cast<std::uint32_t>(rng() % 4);  // which compressor
          op.pred = static_cast<std::int32_t>(rng());
          const int spread = static_cast<int>(rng() % 20);
          std::int64_t delta = static_cast<std::int64_t>(rng() % (1ull << spread)) - (1ll << spread) / 2;
          if (rng() % 50 == 0) delta = static_cast<std::int32_t>(rng());
          // Wrapping addition, as the codec wraps correctors (a signed sum could overflow).
          op.value = static_cast<std::uint32_t>(op.pred) + static_cast<std::uint32_t>(delta);
          if (op.model == 1) { op.pred &= 0xFFFF; op.value &= 0xFFFF; }
          if (op.model == 2) { op.pred &= 0xFF; op.value &= 0xFF; }
          if (op.model == 3) { op.pred %= 1000; op.pred = std::abs(op.pred); op.value = (op.value & 0x7FFFFFFF) % 1000; }
        }
      }
      ops.push_back(op);
    }
    auto make_compressors = [] {
      std::vector<IntegerCompressor> ic;
      ic.emplace_back(32, 3);
      ic.emplace_back(16, 2);
      ic.emplace_back(8, 1);
      ic.emplace_back(0, 1, 8, 1000);
      return ic;
    };
    std::vector<BitModel> bit_models(3);
    std::vector<SymbolModel> symbol_models;
    for (auto s : symbol_counts) symbol_models.emplace_back(s);
    auto ic = make_compressors();
    ArithmeticEncoder enc;
    for (const auto& op : ops) {
      switch (op.kind) {
        case 0: enc.encodeBit(bit_models[op.model], static_cast<std::uint32_t>(op.value)); break;
        case 1: enc.encodeSymbol(symbol_models[op.model], static_cast<std::uint32_t>(op.value)); break;
        case 2: enc.writeBits(op.bits, static_cast<std::uint32_t>(op.value)); break;
        case 3: enc.writeByte(static_cast<std::uint8_t>(op.value)); break;
        case 4: enc.writeShort(static_cast<std::uint16_t>(op.value)); break;
        case 5: enc.writeInt(static_cast<std::uint32_t>(op.value)); break;
        case 6: enc.writeInt64(op.value); break;
        default: ic[op.model].compress(enc, op.pred, static_cast<std::int32_t>(op.value), op.model == 0 ? op.value % 3 : op.value % 2 * (op.model == 1));
      }
    }
    const std::string bytes = enc.finish();
    const auto* data = reinterpret_cast<const std::uint8_t*>(bytes.data());

    for (auto& m : bit_models) m.reset();
    for (auto& m : symbol_models) m.reset();
    auto ic2 = make_compressors();
    ArithmeticDecoder dec(data, bytes.size());
    for (std::size_t i = 0; i < ops.size(); ++i) {
      const auto& op = ops[i];
      std::uint64_t got = 0;
      switch (op.kind) {
        case 0: got = dec.decodeBit(bit_models[op.model]); break;
        case 1: got = dec.decodeSymbol(symbol_models[op.model]); break;
        case 2: got = dec.readBits(op.bits); break;
        case 3: got = dec.readByte(); break;
        case 4: got = dec.readShort(); break;
        case 5: got = dec.readInt(); break;
        case 6: got = dec.readInt64(); break;
        default: got = static_cast<std::uint32_t>(ic2[op.model].decompress(dec, op.pred, op.model == 0 ? op.value % 3 : op.value % 2 * (op.model == 1)));
      }
      ASSERT_EQ(got, op.value) << "seed " << seed << " op " << i << " kind " << op.kind;
    }
    EXPECT_FALSE(dec.overran());
    EXPECT_EQ(dec.bytesConsumed(), bytes.size());

    // Cut short: the decoder reads zeros past the end and reports it.
    ArithmeticDecoder cut(data, bytes.size() / 2);
    for (auto& m : bit_models) m.reset();
    for (auto& m : symbol_models) m.reset();
    auto ic3 = make_compressors();
    for (const auto& op : ops) {
      switch (op.kind) {
        case 0: cut.decodeBit(bit_models[op.model]); break;
        case 1: cut.decodeSymbol(symbol_models[op.model]); break;
        case 2: cut.readBits(op.bits); break;
        case 7: ic3[op.model].decompress(cut, op.pred, 0); break;
        default: cut.readInt();
      }
    }
    EXPECT_TRUE(cut.overran());
    EXPECT_LE(cut.bytesConsumed(), bytes.size() / 2);
  }
}

TEST(LazArithmetic, EmptyStreamAndGarbageNeverCrash) {
  ArithmeticDecoder empty(nullptr, 0);
  EXPECT_TRUE(empty.overran());
  std::mt19937 rng(7);
  std::vector<std::uint8_t> garbage(4096);
  for (auto& b : garbage) b = static_cast<std::uint8_t>(rng());
  ArithmeticDecoder dec(garbage.data(), garbage.size());
  SymbolModel big(2048), small(5);
  BitModel bit;
  IntegerCompressor ic(32, 1);
  for (int i = 0; i < 100000; ++i) {
    EXPECT_LT(dec.decodeSymbol(big), 2048u);
    EXPECT_LT(dec.decodeSymbol(small), 5u);
    dec.decodeBit(bit);
    ic.decompress(dec, i);
  }
  EXPECT_TRUE(dec.overran());
}

}  // namespace
}  // namespace mapstation::io::detail::laz
