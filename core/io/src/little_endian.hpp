#pragma once
// Little-endian loads and stores for the binary formats we parse ourselves (LAS, KITTI .bin, PCD,
// PLY), and big-endian loads for PLY's binary_big_endian. Byte shifts instead of casting buffers,
// so the code is alignment-safe and host-independent.
#include <cstdint>
#include <cstring>
#include <string>
#include <type_traits>

namespace mapstation::io::detail {

template <typename T>
T loadLittleEndian(const unsigned char* p) {
  if constexpr (std::is_floating_point_v<T>) {
    using Bits = std::conditional_t<sizeof(T) == 4, std::uint32_t, std::uint64_t>;
    const Bits bits = loadLittleEndian<Bits>(p);
    T value;
    std::memcpy(&value, &bits, sizeof value);
    return value;
  } else {
    using U = std::make_unsigned_t<T>;
    U value = 0;
    for (std::size_t i = 0; i < sizeof(T); ++i) value |= static_cast<U>(U(p[i]) << (8 * i));
    return static_cast<T>(value);
  }
}

template <typename T>
T loadBigEndian(const unsigned char* p) {
  unsigned char reversed[sizeof(T)];
  for (std::size_t i = 0; i < sizeof(T); ++i) reversed[i] = p[sizeof(T) - 1 - i];
  return loadLittleEndian<T>(reversed);
}

template <typename T>
void storeLittleEndian(unsigned char* p, T value) {
  if constexpr (std::is_floating_point_v<T>) {
    using Bits = std::conditional_t<sizeof(T) == 4, std::uint32_t, std::uint64_t>;
    Bits bits;
    std::memcpy(&bits, &value, sizeof bits);
    storeLittleEndian<Bits>(p, bits);
  } else {
    using U = std::make_unsigned_t<T>;
    const U u = static_cast<U>(value);
    for (std::size_t i = 0; i < sizeof(T); ++i) p[i] = static_cast<unsigned char>(u >> (8 * i));
  }
}

}  // namespace mapstation::io::detail
