#pragma once
// What the MCAP readers (mcap_records.cpp: the data section; mcap_summary.cpp: the footer and
// summary) share: the checked field reader over one record in memory, and the record parsers
// (mcap_record_parsers.cpp) that turn a record's fields into its struct.
#include <cstdint>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "mapstation/io/error.hpp"
#include "mcap_records.hpp"

namespace mapstation::recording::mcap::detail {

inline std::string num(std::uint64_t v) { return std::to_string(v); }

// The uint64 of a record prefix's content length (little-endian).
inline std::uint64_t readU64(const std::uint8_t* p) {
  std::uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}

// The fields of one record held in memory; every read is checked against what is left, and a
// failure names the record and where it starts in the file.
class Fields {
 public:
  Fields(const Source& source, std::uint64_t at, std::uint8_t opcode, const std::uint8_t* data, std::size_t size)
      : source_(source), at_(at), opcode_(opcode), p_(data), end_(data + size) {}

  [[noreturn]] void fail(const std::string& what) const {
    io::failAtByte(source_.name(), at_, std::string(opcodeName(opcode_)) + " record: " + what);
  }
  std::size_t left() const { return static_cast<std::size_t>(end_ - p_); }
  const std::uint8_t* here() const { return p_; }

  template <typename T>
  T integer(const char* field) {
    need(sizeof(T), field);
    T v = 0;
    for (std::size_t i = 0; i < sizeof(T); ++i) v = static_cast<T>(v | (static_cast<std::uint64_t>(p_[i]) << (8 * i)));
    p_ += sizeof(T);
    return v;
  }
  std::string string(const char* field) {
    const std::size_t n = length32(field);
    std::string s(reinterpret_cast<const char*>(p_), n);
    p_ += n;
    return s;
  }
  std::vector<std::uint8_t> bytes(std::uint64_t n, const char* field) {
    need(n, field);
    std::vector<std::uint8_t> b(p_, p_ + n);
    p_ += n;
    return b;
  }
  StringMap stringMap(const char* field) {
    Fields inner = sub(length32(field));
    StringMap m;
    while (inner.left() > 0) {
      std::string key = inner.string(field);
      m[std::move(key)] = inner.string(field);
    }
    return m;
  }
  std::map<std::uint16_t, std::uint64_t> idMap(const char* field) {
    Fields inner = sub(length32(field));
    std::map<std::uint16_t, std::uint64_t> m;
    while (inner.left() > 0) {
      const auto key = inner.integer<std::uint16_t>(field);
      m[key] = inner.integer<std::uint64_t>(field);
    }
    return m;
  }
  std::vector<std::pair<std::uint64_t, std::uint64_t>> pairs(const char* field) {
    const std::size_t n = length32(field);
    if (n % 16 != 0) fail("field '" + std::string(field) + "' holds " + num(n) + " bytes, not a whole number of 16-byte entries");
    Fields inner = sub(n);
    std::vector<std::pair<std::uint64_t, std::uint64_t>> v;
    v.reserve(n / 16);
    while (inner.left() > 0) {
      const auto a = inner.integer<std::uint64_t>(field);
      v.emplace_back(a, inner.integer<std::uint64_t>(field));
    }
    return v;
  }

  // One field into `out`, its encoding chosen by its type (integers little-endian, strings,
  // bytes and maps with a uint32 length), so a record parser is one chain of named fields.
  template <typename T, typename = std::enable_if_t<std::is_integral_v<T>>>
  Fields& read(const char* field, T& out) {
    out = integer<T>(field);
    return *this;
  }
  Fields& read(const char* field, std::string& out) {
    out = string(field);
    return *this;
  }
  Fields& read(const char* field, std::vector<std::uint8_t>& out) {
    out = bytes(length32(field), field);
    return *this;
  }
  Fields& read(const char* field, StringMap& out) {
    out = stringMap(field);
    return *this;
  }
  Fields& read(const char* field, std::map<std::uint16_t, std::uint64_t>& out) {
    out = idMap(field);
    return *this;
  }
  Fields& read(const char* field, std::vector<std::pair<std::uint64_t, std::uint64_t>>& out) {
    out = pairs(field);
    return *this;
  }

 private:
  void need(std::uint64_t n, const char* field) const {
    if (n > left()) {
      fail("field '" + std::string(field) + "' needs " + num(n) + " bytes but only " + num(left()) +
           " are left in the record");
    }
  }
  std::size_t length32(const char* field) {
    const auto n = integer<std::uint32_t>(field);
    need(n, field);
    return n;
  }
  Fields sub(std::size_t n) {
    Fields inner(source_, at_, opcode_, p_, n);
    p_ += n;
    return inner;
  }

  const Source& source_;
  std::uint64_t at_;
  std::uint8_t opcode_;
  const std::uint8_t* p_;
  const std::uint8_t* end_;
};

// The opcodes this reader knows (others are skipped, as the specification asks).
inline bool isKnown(std::uint8_t opcode) { return opcode >= kHeader && opcode <= kDataEnd; }

Footer parseFooter(Fields& f);
MessageIndex parseMessageIndex(Fields& f);
// The CRC covers every field before it; the data is kept only when `keep_data`.
Attachment parseAttachment(Fields& f, const std::uint8_t* record_start, bool keep_data);

// Dispatches a record held in memory to the visitor; false when a message visit stopped.
// Chunk, Attachment, Footer and DataEnd are handled by the caller.
bool dispatch(Fields& f, std::uint8_t opcode, Visitor& v, std::uint64_t at);

// A chunk's records decompressed into `uncompressed` (or `compressed` itself when the chunk is
// not compressed), checked against the declared size; failures name the chunk through `ff`.
const std::vector<std::uint8_t>& decompressChunk(const Fields& ff, const Chunk& c, const std::vector<std::uint8_t>& compressed,
                                                 std::vector<std::uint8_t>& uncompressed);

// The most a compressed size can expand to with `compression`.
std::uint64_t expansionLimit(const std::string& compression, std::uint64_t compressed);

// Both magics and the footer; returns the footer's offset.
std::uint64_t checkEnds(Source& s, Footer& footer);
// The summary CRC, when the footer has one.
void checkSummaryCrc(Source& s, const Footer& footer, std::uint64_t footer_at, const ReadOptions& options);

}  // namespace mapstation::recording::mcap::detail
