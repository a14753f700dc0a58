// Walking a definition over the bytes of a message (see message_value.hpp).
#include "message_value.hpp"

#include <algorithm>
#include <cstdint>

namespace mapstation::recording::detail {
namespace {

constexpr std::size_t kExtraValues = 1024;  // Values a message may have beyond one per byte

std::size_t saturatingAdd(std::size_t a, std::size_t b) { return b > SIZE_MAX - a ? SIZE_MAX : a + b; }
std::size_t saturatingMul(std::size_t a, std::size_t b) { return a != 0 && b > SIZE_MAX / a ? SIZE_MAX : a * b; }

// The fewest bytes an instance of `spec` can take (a bound for element counts), saturating.
std::size_t minimumSize(const MessageSpec& spec, int depth = 0) {
  if (depth > 40) return 0;
  std::size_t total = 0;
  for (const FieldSpec& f : spec.fields) {
    std::size_t one = f.primitive == Primitive::String ? 4
                      : f.primitive == Primitive::None ? (f.type ? minimumSize(*f.type, depth + 1) : 0)
                                                       : primitiveSize(f.primitive);
    if (f.array == FieldSpec::Array::Variable) one = 4;
    else if (f.array == FieldSpec::Array::Fixed) one = saturatingMul(one, f.fixed_length);
    total = saturatingAdd(total, one);
  }
  return total;
}

class Walker {
 public:
  Walker(SerializedReader& r, std::size_t max_values) : r_(r), max_values_(max_values) {}

  Value structValue(const MessageSpec& spec, const std::string& path) {
    spend(1, path);
    Value v;
    v.kind = Value::Kind::Struct;
    v.spec = &spec;
    v.items.reserve(spec.fields.size());
    for (const FieldSpec& f : spec.fields) v.items.push_back(field(f, path.empty() ? f.name : path + "." + f.name));
    return v;
  }

 private:
  // Counts `n` more Values; a message may have at most one per byte (plus kExtraValues).
  void spend(std::size_t n, const std::string& path) {
    if (n > max_values_ - values_) {
      throw DecodeError(path + " at byte " + std::to_string(r_.position()) + " of the message makes more than " +
                        std::to_string(max_values_) + " values for a message of " +
                        std::to_string(max_values_ - kExtraValues) + " bytes");
    }
    values_ += n;
  }

  Value field(const FieldSpec& f, const std::string& path) {
    if (f.array == FieldSpec::Array::None) return single(f, path);
    spend(1, path);
    std::size_t count = f.fixed_length;
    if (f.array == FieldSpec::Array::Variable) count = r_.readUInt32("the length of " + path);
    if (f.primitive != Primitive::None && f.primitive != Primitive::String) {
      const std::size_t size = primitiveSize(f.primitive);
      Value v;
      v.kind = Value::Kind::Primitive;
      v.primitive = f.primitive;
      v.is_array = true;
      v.count = count;
      if (count > 0) {
        r_.align(size);
        if (count > r_.remaining() / size) {
          throw DecodeError(path + " has " + std::to_string(count) + " elements of " + std::to_string(size) +
                            " bytes but only " + std::to_string(r_.remaining()) + " bytes are left at byte " +
                            std::to_string(r_.position()) + " of the message");
        }
        v.offset = r_.take(count * size, path);
      }
      return v;
    }
    // An element of a type that serializes to nothing still counts as a byte.
    const std::size_t least = std::max<std::size_t>(1, f.primitive == Primitive::String ? 4 : minimumSize(*f.type));
    if (count > r_.remaining() / least) {
      throw DecodeError(path + " has " + std::to_string(count) + " elements, more than the " +
                        std::to_string(r_.remaining()) + " bytes left at byte " + std::to_string(r_.position()) +
                        " of the message can hold");
    }
    if (f.primitive == Primitive::String) {
      Value v;
      v.kind = Value::Kind::StringArray;
      v.is_array = true;
      v.count = count;
      v.items.reserve(count);
      for (std::size_t i = 0; i < count; ++i) v.items.push_back(single(f, path + "[" + std::to_string(i) + "]"));
      return v;
    }
    if (Value flat; flatLayout(*f.type, flat)) {
      flat.count = count;
      if (count > 0) {
        r_.align(primitiveSize(f.type->fields.front().primitive));
        const std::size_t last = flat.member_offsets.back() + primitiveSize(f.type->fields.back().primitive);
        if (count - 1 > (r_.remaining() < last ? 0 : (r_.remaining() - last) / flat.stride) || r_.remaining() < last) {
          throw DecodeError(path + " has " + std::to_string(count) + " elements of " + std::to_string(flat.stride) +
                            " bytes but only " + std::to_string(r_.remaining()) + " bytes are left at byte " +
                            std::to_string(r_.position()) + " of the message");
        }
        flat.offset = r_.take((count - 1) * flat.stride + last, path);
      }
      return flat;
    }
    Value v;
    v.kind = Value::Kind::StructArray;
    v.spec = f.type;
    v.is_array = true;
    v.count = count;
    v.items.reserve(count);
    for (std::size_t i = 0; i < count; ++i) v.items.push_back(structValue(*f.type, path + "[" + std::to_string(i) + "]"));
    return v;
  }

  Value single(const FieldSpec& f, const std::string& path) {
    if (f.primitive == Primitive::None) return structValue(*f.type, path);
    spend(1, path);
    Value v;
    if (f.primitive == Primitive::String) {
      v.kind = Value::Kind::String;
      std::size_t length = r_.readUInt32("the length of " + path);
      v.offset = r_.take(length, path);
      if (r_.isCdr() && length > 0 && r_.data()[v.offset + length - 1] == 0) --length;  // the NUL
      v.count = length;
      return v;
    }
    v.kind = Value::Kind::Primitive;
    v.primitive = f.primitive;
    r_.align(primitiveSize(f.primitive));
    v.offset = r_.take(primitiveSize(f.primitive), path);
    return v;
  }

  // Whether every element of `spec` has the same layout (all scalar primitives, and in CDR the
  // first field aligned as strictly as any, so each element starts equally aligned).
  bool flatLayout(const MessageSpec& spec, Value& out) const {
    if (spec.fields.empty()) return false;
    std::size_t align_first = 0, align_max = 1, at = 0;
    out.member_offsets.clear();
    for (const FieldSpec& f : spec.fields) {
      if (f.array != FieldSpec::Array::None || f.primitive == Primitive::None || f.primitive == Primitive::String) {
        return false;
      }
      const std::size_t size = primitiveSize(f.primitive);
      const std::size_t a = r_.alignmentOf(size);
      if (align_first == 0) align_first = a;
      align_max = std::max(align_max, a);
      at = (at + a - 1) / a * a;
      out.member_offsets.push_back(at);
      at += size;
    }
    if (align_first != align_max) return false;
    out.kind = Value::Kind::FlatStructArray;
    out.spec = &spec;
    out.is_array = true;
    out.stride = (at + align_max - 1) / align_max * align_max;
    return true;
  }

  SerializedReader& r_;
  std::size_t max_values_;
  std::size_t values_ = 0;
};

}  // namespace

DecodedMessage::DecodedMessage(const std::uint8_t* data, std::size_t size, MessageEncoding encoding,
                               const MessageSpec& top)
    : data_(data) {
  SerializedReader reader(data, size, encoding);
  big_endian_ = reader.bigEndian();
  root_ = Walker(reader, saturatingAdd(size, kExtraValues)).structValue(top, "");
}

const Value* DecodedMessage::member(const Value& s, const char* name) const {
  if (s.kind != Value::Kind::Struct || !s.spec) return nullptr;
  const int i = s.spec->indexOf(name);
  return i < 0 ? nullptr : &s.items[static_cast<std::size_t>(i)];
}

double DecodedMessage::number(const Value& v, std::size_t i) const {
  if (v.kind != Value::Kind::Primitive || i >= v.count) return 0.0;
  return loadNumber(data_ + v.offset + i * primitiveSize(v.primitive), v.primitive, big_endian_);
}

std::int64_t DecodedMessage::integer(const Value& v, std::size_t i) const {
  if (v.kind != Value::Kind::Primitive || i >= v.count) return 0;
  return loadInteger(data_ + v.offset + i * primitiveSize(v.primitive), v.primitive, big_endian_);
}

std::string DecodedMessage::text(const Value& v) const {
  if (v.kind != Value::Kind::String) return "";
  return std::string(reinterpret_cast<const char*>(data_ + v.offset), v.count);
}

double DecodedMessage::elementNumber(const Value& array, std::size_t i, int member_index) const {
  if (i >= array.count || member_index < 0 || !array.spec) return 0.0;
  const auto m = static_cast<std::size_t>(member_index);
  if (array.kind == Value::Kind::FlatStructArray) {
    return loadNumber(data_ + array.offset + i * array.stride + array.member_offsets[m], array.spec->fields[m].primitive,
                      big_endian_);
  }
  if (array.kind == Value::Kind::StructArray) return number(array.items[i].items[m]);
  return 0.0;
}

double stampSeconds(const DecodedMessage& m, const Value& stamp) {
  if (stamp.kind != Value::Kind::Struct || stamp.items.size() < 2) return 0.0;
  return m.number(stamp.items[0]) + m.number(stamp.items[1]) * 1e-9;
}

}  // namespace mapstation::recording::detail
