// Where MCAP bytes come from (a file, or memory for tests) and the CRC-32 that checks them.
#include <array>
#include <cstring>
#include <limits>

#include "mapstation/io/error.hpp"
#include "mcap_records.hpp"

namespace mapstation::recording::mcap {

std::uint32_t crc32(const std::uint8_t* data, std::size_t size, std::uint32_t crc) {
  static const std::array<std::uint32_t, 256> table = [] {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t i = 0; i < 256; ++i) {
      std::uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  crc = ~crc;
  for (std::size_t i = 0; i < size; ++i) crc = table[(crc ^ data[i]) & 0xFF] ^ (crc >> 8);
  return ~crc;
}

FileSource::FileSource(const std::filesystem::path& file) : Source(file) {
  size_ = io::fileSizeOrFail(file);
  in_.open(file, std::ios::binary);
  if (!in_) io::fail(file, "cannot be opened for reading");
}

void FileSource::read(std::uint64_t offset, void* out, std::size_t n) {
  if (n == 0) return;  // `out` may be the null data() of an empty buffer
  if (offset > size_ || n > size_ - offset) io::failAtByte(name(), offset, "read past the end of the file");
  if (offset != position_) {  // sequential reads keep the stream's buffer
    in_.clear();
    in_.seekg(static_cast<std::streamoff>(offset));
  }
  in_.read(static_cast<char*>(out), static_cast<std::streamsize>(n));
  if (static_cast<std::size_t>(in_.gcount()) != n) {
    position_ = std::numeric_limits<std::uint64_t>::max();
    io::failAtByte(name(), offset, "cannot read " + std::to_string(n) + " bytes (I/O error or the file shrank)");
  }
  position_ = offset + n;
}

void MemorySource::read(std::uint64_t offset, void* out, std::size_t n) {
  if (offset > bytes_.size() || n > bytes_.size() - offset) io::failAtByte(name(), offset, "read past the end of the file");
  if (n > 0) std::memcpy(out, bytes_.data() + offset, n);
}

}  // namespace mapstation::recording::mcap
