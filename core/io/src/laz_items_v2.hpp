#pragma once
// The LASzip "version 2" item coders of point formats 0-3: point10 (the 20 bytes every format
// starts with), gpstime11 (the GPS time double), rgb12 (three uint16 colours) and byte (extra
// bytes, one model per byte). Each keeps the previous record of its chunk as its prediction
// context; `init` takes the chunk's first record (stored raw), then `decode`/`encode` code the
// following records. laz_pointwise.cpp runs them over a chunk.
#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "laz_arithmetic.hpp"

namespace mapstation::io::detail::laz {

// The running median of the last five values (point10 predicts x and y differences with it).
class Median5 {
 public:
  std::int32_t get() const { return v_[2]; }
  void add(std::int32_t value);

 private:
  std::array<std::int32_t, 5> v_{};
  bool high_ = true;  // which side of the median the next value replaces
};

class ItemCoder {
 public:
  virtual ~ItemCoder() = default;
  virtual void init(const std::uint8_t* first) = 0;
  virtual void decode(ArithmeticDecoder& dec, std::uint8_t* out) = 0;
  virtual void encode(ArithmeticEncoder& enc, const std::uint8_t* in) = 0;
};

class Point10Coder final : public ItemCoder {
 public:
  Point10Coder();
  void init(const std::uint8_t* first) override;
  void decode(ArithmeticDecoder& dec, std::uint8_t* out) override;
  void encode(ArithmeticEncoder& enc, const std::uint8_t* in) override;

 private:
  // A model per previous value of a byte field, made the first time that value is seen.
  SymbolModel& model(std::array<std::unique_ptr<SymbolModel>, 256>& models, std::uint8_t previous);

  std::uint8_t last_[20] = {};
  std::array<std::uint16_t, 16> last_intensity_{};
  std::array<Median5, 16> dx_median_, dy_median_;
  std::array<std::int32_t, 8> last_z_{};
  SymbolModel changed_;
  std::array<SymbolModel, 2> scan_angle_;
  std::array<std::unique_ptr<SymbolModel>, 256> flags_, classification_, user_data_;
  IntegerCompressor ic_intensity_, ic_source_, ic_dx_, ic_dy_, ic_z_;
};

class GpsTime11Coder final : public ItemCoder {
 public:
  GpsTime11Coder();
  void init(const std::uint8_t* first) override;
  void decode(ArithmeticDecoder& dec, std::uint8_t* out) override;
  void encode(ArithmeticEncoder& enc, const std::uint8_t* in) override;

 private:
  void startSequence(std::int64_t time);
  // Up to four interleaved time sequences (e.g. several scanner channels), each with the last
  // time and the last integer difference between the times' bit patterns.
  unsigned last_ = 0, next_ = 0;
  std::array<std::int64_t, 4> time_{};
  std::array<std::int32_t, 4> diff_{};
  std::array<std::int32_t, 4> extreme_count_{};
  SymbolModel multi_, zero_diff_;
  IntegerCompressor ic_;
};

class Rgb12Coder final : public ItemCoder {
 public:
  Rgb12Coder();
  void init(const std::uint8_t* first) override;
  void decode(ArithmeticDecoder& dec, std::uint8_t* out) override;
  void encode(ArithmeticEncoder& enc, const std::uint8_t* in) override;

 private:
  std::array<std::uint16_t, 3> last_{};
  SymbolModel used_;
  std::array<SymbolModel, 6> diff_;
};

class ByteCoder final : public ItemCoder {
 public:
  explicit ByteCoder(std::size_t size);
  void init(const std::uint8_t* first) override;
  void decode(ArithmeticDecoder& dec, std::uint8_t* out) override;
  void encode(ArithmeticEncoder& enc, const std::uint8_t* in) override;

 private:
  std::vector<std::uint8_t> last_;
  std::vector<SymbolModel> models_;
};

}  // namespace mapstation::io::detail::laz
