// Parsing ROS 1 bag records and their name=value header fields.
#include "ros1_records.hpp"

#include <cstring>

namespace mapstation::recording::detail::ros1 {

const char* opName(std::uint8_t op) {
  switch (op) {
    case kMessageData: return "message data";
    case kBagHeader: return "bag header";
    case kIndexData: return "index data";
    case kChunk: return "chunk";
    case kChunkInfo: return "chunk info";
    case kConnection: return "connection";
    default: return "unknown";
  }
}

std::uint32_t loadU32(const std::uint8_t* p) {
  return std::uint32_t(p[0]) | std::uint32_t(p[1]) << 8 | std::uint32_t(p[2]) << 16 | std::uint32_t(p[3]) << 24;
}

std::uint64_t loadU64(const std::uint8_t* p) { return std::uint64_t(loadU32(p)) | std::uint64_t(loadU32(p + 4)) << 32; }

Fields::Fields(const std::uint8_t* data, std::size_t size) {
  std::size_t at = 0;
  while (at < size) {
    if (size - at < 4) {
      throw RecordError("a header field length at header byte " + std::to_string(at) + " is cut off (" +
                        std::to_string(size - at) + " of 4 bytes)");
    }
    const std::uint32_t length = loadU32(data + at);
    at += 4;
    if (length > size - at) {
      throw RecordError("a header field of " + std::to_string(length) + " bytes at header byte " +
                        std::to_string(at - 4) + " runs past the header's " + std::to_string(size) + " bytes");
    }
    const auto* begin = reinterpret_cast<const char*>(data + at);
    const void* eq = std::memchr(begin, '=', length);
    if (!eq) throw RecordError("a header field at header byte " + std::to_string(at - 4) + " has no '='");
    const auto name_length = static_cast<std::size_t>(static_cast<const char*>(eq) - begin);
    values_[std::string(begin, name_length)] = std::string(begin + name_length + 1, length - name_length - 1);
    at += length;
  }
}

const std::string& Fields::raw(const std::string& name, std::size_t size) const {
  const auto it = values_.find(name);
  if (it == values_.end()) throw RecordError("the record header has no '" + name + "' field");
  if (size != 0 && it->second.size() != size) {
    throw RecordError("the record header field '" + name + "' is " + std::to_string(it->second.size()) +
                      " bytes, not " + std::to_string(size));
  }
  return it->second;
}

std::uint8_t Fields::u8(const std::string& name) const { return static_cast<std::uint8_t>(raw(name, 1)[0]); }
std::uint32_t Fields::u32(const std::string& name) const {
  return loadU32(reinterpret_cast<const std::uint8_t*>(raw(name, 4).data()));
}
std::uint64_t Fields::u64(const std::string& name) const {
  return loadU64(reinterpret_cast<const std::uint8_t*>(raw(name, 8).data()));
}
std::int64_t Fields::timeNs(const std::string& name) const {
  const auto* p = reinterpret_cast<const std::uint8_t*>(raw(name, 8).data());
  return std::int64_t(loadU32(p)) * 1000000000 + std::int64_t(loadU32(p + 4));
}
const std::string& Fields::text(const std::string& name) const { return raw(name, 0); }
std::string Fields::textOr(const std::string& name, const std::string& fallback) const {
  const auto it = values_.find(name);
  return it == values_.end() ? fallback : it->second;
}

Record parseRecord(const std::uint8_t* data, std::size_t size, std::size_t at) {
  auto need = [&](std::size_t from, std::size_t bytes, const char* what) {
    if (from > size || bytes > size - from) {
      throw RecordTruncated(std::string("the ") + what + " needs " + std::to_string(bytes) + " bytes at byte " +
                            std::to_string(from) + " but only " + std::to_string(from > size ? 0 : size - from) +
                            " are left");
    }
  };
  need(at, 4, "record header length");
  const std::uint32_t header_size = loadU32(data + at);
  need(at + 4, header_size, "record header");
  Record r;
  r.fields = Fields(data + at + 4, header_size);
  r.op = r.fields.u8("op");
  const std::size_t data_len_at = at + 4 + header_size;
  need(data_len_at, 4, "record data length");
  r.data_size = loadU32(data + data_len_at);
  r.data_offset = data_len_at + 4;
  need(r.data_offset, r.data_size, "record data");
  r.end = r.data_offset + r.data_size;
  return r;
}

}  // namespace mapstation::recording::detail::ros1
