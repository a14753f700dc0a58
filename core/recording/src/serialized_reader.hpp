#pragma once
// Reading primitives out of a serialized message, ROS 1 or CDR, with every read checked against
// the bytes left.
//   ROS 1: packed little-endian, no padding; strings and variable arrays as a uint32 count then
//          the bytes / elements.
//   CDR:   a 4-byte encapsulation header (byte 1: 0 big-endian, 1 little-endian; 6/7 the XCDR2
//          forms), then each primitive aligned to its size (XCDR2: at most 4) counted from after
//          the header; strings as a uint32 length that includes the terminating NUL.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "mapstation/recording/bag.hpp"
#include "message_definition.hpp"

namespace mapstation::recording::detail {

// What is wrong with the bytes of one message; converters wrap it in an io::IoError naming the
// bag, the topic and the message location.
class DecodeError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A primitive at `p`, in the given byte order, as a double / as an integer.
double loadNumber(const std::uint8_t* p, Primitive type, bool big_endian);
std::int64_t loadInteger(const std::uint8_t* p, Primitive type, bool big_endian);

class SerializedReader {
 public:
  SerializedReader(const std::uint8_t* data, std::size_t size, MessageEncoding encoding);

  const std::uint8_t* data() const { return data_; }
  std::size_t size() const { return size_; }
  bool bigEndian() const { return big_endian_; }
  bool isCdr() const { return cdr_; }
  std::size_t position() const { return pos_; }
  std::size_t remaining() const { return size_ - pos_; }
  // The alignment a primitive of `bytes` gets (1 for ROS 1).
  std::size_t alignmentOf(std::size_t bytes) const;
  // Skips CDR padding so the next read of `bytes` is aligned.
  void align(std::size_t bytes);
  // Claims `bytes` bytes for `what` and returns their offset; throws DecodeError when fewer are left.
  std::size_t take(std::size_t bytes, const std::string& what);
  std::uint32_t readUInt32(const std::string& what);

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
  std::size_t origin_ = 0;  // where CDR alignment counts from
  std::size_t max_align_ = 1;
  bool cdr_ = false;
  bool big_endian_ = false;
};

}  // namespace mapstation::recording::detail
