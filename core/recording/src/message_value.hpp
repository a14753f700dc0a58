#pragma once
// A message decoded along its definition into views of its bytes: every size checked, nothing
// copied. Primitive fields and primitive arrays are (offset, count); strings (offset, length);
// structs hold one Value per field; arrays of structs hold one Value per element, or, when the
// element is all fixed-size primitives with the same layout in every element, a stride and the
// member offsets (a Livox point cloud stays one Value).
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "message_definition.hpp"
#include "serialized_reader.hpp"

namespace mapstation::recording::detail {

struct Value {
  enum class Kind { Primitive, String, Struct, StructArray, FlatStructArray, StringArray } kind = Kind::Struct;
  const MessageSpec* spec = nullptr;  // Struct and the struct arrays: the element type
  Primitive primitive = Primitive::None;
  std::size_t offset = 0;  // first byte (Primitive, String, FlatStructArray)
  std::size_t count = 1;   // elements (arrays), characters (String)
  bool is_array = false;
  std::size_t stride = 0;                    // FlatStructArray
  std::vector<std::size_t> member_offsets;   // FlatStructArray, per field of `spec`
  std::vector<Value> items;                  // Struct: per field; StructArray / StringArray: per element
};

class DecodedMessage {
 public:
  DecodedMessage(const std::uint8_t* data, std::size_t size, MessageEncoding encoding, const MessageSpec& top);

  const Value& root() const { return root_; }
  const std::uint8_t* data() const { return data_; }
  bool bigEndian() const { return big_endian_; }

  // The field `name` of a Struct value, or nullptr.
  const Value* member(const Value& s, const char* name) const;
  // Primitive value (element i of an array).
  double number(const Value& v, std::size_t i = 0) const;
  std::int64_t integer(const Value& v, std::size_t i = 0) const;
  std::string text(const Value& v) const;
  // Field `member_index` of element i of a struct array (flat or not) as a number.
  double elementNumber(const Value& array, std::size_t i, int member_index) const;

 private:
  const std::uint8_t* data_;
  bool big_endian_;
  Value root_;
};

// A header.stamp-like value (ROS 1 time: secs/nsecs; ROS 2 Time: sec/nanosec) in seconds.
double stampSeconds(const DecodedMessage& m, const Value& stamp);

}  // namespace mapstation::recording::detail
