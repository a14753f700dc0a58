// Bounds-checked primitive reads for ROS 1 serialization and CDR.
#include "serialized_reader.hpp"

#include <cstring>

namespace mapstation::recording::detail {
namespace {

template <typename T>
T loadAs(const std::uint8_t* p, bool big_endian) {
  std::uint8_t bytes[sizeof(T)];
  std::memcpy(bytes, p, sizeof(T));
  if (big_endian) {
    for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(bytes[i], bytes[sizeof(T) - 1 - i]);
  }
  T value;
  std::memcpy(&value, bytes, sizeof(T));
  return value;
}

}  // namespace

double loadNumber(const std::uint8_t* p, Primitive type, bool big_endian) {
  switch (type) {
    case Primitive::Float32: return static_cast<double>(loadAs<float>(p, big_endian));
    case Primitive::Float64: return loadAs<double>(p, big_endian);
    case Primitive::UInt64: return static_cast<double>(loadAs<std::uint64_t>(p, big_endian));
    default: return static_cast<double>(loadInteger(p, type, big_endian));
  }
}

std::int64_t loadInteger(const std::uint8_t* p, Primitive type, bool big_endian) {
  switch (type) {
    case Primitive::Bool: return *p != 0;
    case Primitive::Int8: return static_cast<std::int8_t>(*p);
    case Primitive::UInt8: return *p;
    case Primitive::Int16: return loadAs<std::int16_t>(p, big_endian);
    case Primitive::UInt16: return loadAs<std::uint16_t>(p, big_endian);
    case Primitive::Int32: return loadAs<std::int32_t>(p, big_endian);
    case Primitive::UInt32: return loadAs<std::uint32_t>(p, big_endian);
    case Primitive::Int64: return loadAs<std::int64_t>(p, big_endian);
    case Primitive::UInt64: return static_cast<std::int64_t>(loadAs<std::uint64_t>(p, big_endian));
    case Primitive::Float32: {
      const float f = loadAs<float>(p, big_endian);
      return f > -9.2e18f && f < 9.2e18f ? static_cast<std::int64_t>(f) : 0;
    }
    case Primitive::Float64: {
      const double d = loadAs<double>(p, big_endian);
      return d > -9.2e18 && d < 9.2e18 ? static_cast<std::int64_t>(d) : 0;
    }
    case Primitive::String: case Primitive::None: return 0;
  }
  return 0;
}

SerializedReader::SerializedReader(const std::uint8_t* data, std::size_t size, MessageEncoding encoding)
    : data_(data), size_(size), cdr_(encoding == MessageEncoding::Cdr) {
  if (!cdr_) return;
  if (size < 4) {
    throw DecodeError("the message is " + std::to_string(size) + " bytes, shorter than the 4-byte CDR header");
  }
  const std::uint8_t kind = data[1];
  if (data[0] != 0 || (kind != 0 && kind != 1 && kind != 6 && kind != 7)) {
    throw DecodeError("unsupported CDR encapsulation " + std::to_string(data[0]) + " " + std::to_string(kind) +
                      " (plain CDR or XCDR2, big or little endian, expected)");
  }
  big_endian_ = (kind & 1) == 0;
  max_align_ = kind >= 6 ? 4 : 8;
  pos_ = origin_ = 4;
}

std::size_t SerializedReader::alignmentOf(std::size_t bytes) const {
  if (!cdr_ || bytes <= 1) return 1;
  return bytes < max_align_ ? bytes : max_align_;
}

void SerializedReader::align(std::size_t bytes) {
  const std::size_t a = alignmentOf(bytes);
  if (a <= 1) return;
  const std::size_t misalign = (pos_ - origin_) % a;
  if (misalign == 0) return;
  const std::size_t pad = a - misalign;
  if (pad > remaining()) {
    throw DecodeError("the message ends at byte " + std::to_string(size_) + " inside CDR padding");
  }
  pos_ += pad;
}

std::size_t SerializedReader::take(std::size_t bytes, const std::string& what) {
  if (bytes > remaining()) {
    throw DecodeError(what + " needs " + std::to_string(bytes) + " bytes at byte " + std::to_string(pos_) +
                      " of the message but only " + std::to_string(remaining()) + " are left (message size " +
                      std::to_string(size_) + ")");
  }
  const std::size_t at = pos_;
  pos_ += bytes;
  return at;
}

std::uint32_t SerializedReader::readUInt32(const std::string& what) {
  align(4);
  const std::size_t at = take(4, what);
  return static_cast<std::uint32_t>(loadInteger(data_ + at, Primitive::UInt32, big_endian_));
}

}  // namespace mapstation::recording::detail
