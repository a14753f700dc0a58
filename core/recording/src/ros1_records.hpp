#pragma once
// ROS 1 bag format 2.0 records (http://wiki.ros.org/Bags/Format/2.0): each is
//   uint32 header_len, header (fields: uint32 field_len, "name=value"), uint32 data_len, data
// and the header's `op` field says what it is.
#include <cstddef>
#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>

namespace mapstation::recording::detail::ros1 {

enum Op : std::uint8_t {
  kMessageData = 0x02,
  kBagHeader = 0x03,
  kIndexData = 0x04,
  kChunk = 0x05,
  kChunkInfo = 0x06,
  kConnection = 0x07,
};
const char* opName(std::uint8_t op);

// A record's header fields; values are raw bytes (numbers little-endian).
class Fields {
 public:
  // Parses `size` bytes of name=value fields; throws RecordError on a malformed field.
  Fields(const std::uint8_t* data, std::size_t size);
  Fields() = default;

  bool has(const std::string& name) const { return values_.count(name) != 0; }
  // Throw RecordError naming the field when it is missing or of the wrong size.
  std::uint8_t u8(const std::string& name) const;
  std::uint32_t u32(const std::string& name) const;
  std::uint64_t u64(const std::string& name) const;
  // ROS time (uint32 sec, uint32 nsec) as nanoseconds.
  std::int64_t timeNs(const std::string& name) const;
  const std::string& text(const std::string& name) const;
  std::string textOr(const std::string& name, const std::string& fallback) const;

 private:
  const std::string& raw(const std::string& name, std::size_t size) const;
  std::map<std::string, std::string> values_;
};

// What is wrong with a record (the reader adds the file and the offset).
class RecordError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};
// The bytes end inside a record: a recording cut off (the reader may tolerate it at the end).
class RecordTruncated : public RecordError {
 public:
  using RecordError::RecordError;
};

// A record inside a block of memory (a decompressed chunk): its fields and where its data lies.
struct Record {
  std::uint8_t op = 0;
  Fields fields;
  std::size_t data_offset = 0;
  std::uint32_t data_size = 0;
  std::size_t end = 0;  // where the next record starts
};
// Parses the record at `at` of `size` bytes; throws RecordTruncated / RecordError.
Record parseRecord(const std::uint8_t* data, std::size_t size, std::size_t at);

std::uint32_t loadU32(const std::uint8_t* p);
std::uint64_t loadU64(const std::uint8_t* p);

}  // namespace mapstation::recording::detail::ros1
