// sensor_msgs/PointCloud2 -> LidarScan, for any field layout. Per-point time comes from the first
// of t (Ouster, uint32 ns), time (Velodyne, float32 s), timestamp (Hesai, float64 absolute s),
// offset_time (Livox driver2, uint32 ns); integers are nanoseconds, floats seconds (or ns when
// too large to be seconds), and absolute times are made relative to header.stamp.
#include <cmath>
#include <optional>

#include "converters.hpp"

namespace mapstation::recording::detail {
namespace {

// sensor_msgs/PointField datatypes.
std::optional<Primitive> pointFieldType(std::int64_t datatype) {
  switch (datatype) {
    case 1: return Primitive::Int8;
    case 2: return Primitive::UInt8;
    case 3: return Primitive::Int16;
    case 4: return Primitive::UInt16;
    case 5: return Primitive::Int32;
    case 6: return Primitive::UInt32;
    case 7: return Primitive::Float32;
    case 8: return Primitive::Float64;
    default: return std::nullopt;
  }
}

struct CloudField {
  std::string name;
  std::size_t offset = 0;
  Primitive type = Primitive::None;
};

bool isInteger(Primitive p) { return p != Primitive::Float32 && p != Primitive::Float64; }

// A size field must be an unsigned integer of at most 32 bits (the definition comes from the
// bag's stored text, which may declare it otherwise).
bool isSmallUnsigned(Primitive p) { return p == Primitive::UInt8 || p == Primitive::UInt16 || p == Primitive::UInt32; }

// a * b, or DecodeError naming `what` when it does not fit in 64 bits.
std::uint64_t checkedMul(std::uint64_t a, std::uint64_t b, const char* what) {
  if (a != 0 && b > UINT64_MAX / a) {
    throw DecodeError(std::string(what) + " (" + std::to_string(a) + " x " + std::to_string(b) + ") overflows");
  }
  return a * b;
}

constexpr double kAbsoluteAfter = 1e6;    // seconds: a per-point time beyond ~11 days is absolute
constexpr double kNanosecondsAbove = 1e14;  // a float time this large is in nanoseconds

}  // namespace

LidarScan convertPointCloud2(const DecodedMessage& m) {
  LidarScan scan;
  scan.stamp = headerStamp(m, &scan.frame_id);
  const Value& root = m.root();
  auto scalar = [&](const char* name) -> std::uint64_t {
    const Value& v = requireMember(m, root, name, name);
    if (v.kind != Value::Kind::Primitive || v.is_array) throw DecodeError(std::string(name) + " is not a number");
    if (std::string(name) != "is_bigendian" && !isSmallUnsigned(v.primitive)) {
      throw DecodeError(std::string(name) + " is not an unsigned integer of at most 32 bits in the definition");
    }
    return static_cast<std::uint64_t>(m.integer(v));
  };
  const std::uint64_t height = scalar("height"), width = scalar("width");
  const std::uint64_t point_step = scalar("point_step"), row_step = scalar("row_step");
  const bool big_endian = scalar("is_bigendian") != 0;
  const Value& data = requireMember(m, root, "data", "data");
  const Value& fields = requireMember(m, root, "fields", "fields");
  if (data.kind != Value::Kind::Primitive || !data.is_array || primitiveSize(data.primitive) != 1) {
    throw DecodeError("data is not a byte array");
  }
  if (fields.kind != Value::Kind::StructArray || !fields.spec) throw DecodeError("fields is not an array of PointField");

  std::vector<CloudField> layout;
  const int name_i = fields.spec->indexOf("name"), offset_i = fields.spec->indexOf("offset");
  const int type_i = fields.spec->indexOf("datatype");
  if (name_i < 0 || offset_i < 0 || type_i < 0) throw DecodeError("PointField lacks name, offset or datatype");
  const int count_i = fields.spec->indexOf("count");
  for (int i : {offset_i, count_i}) {
    if (i < 0) continue;
    const FieldSpec& fs = fields.spec->fields[static_cast<std::size_t>(i)];
    if (fs.array != FieldSpec::Array::None || !isSmallUnsigned(fs.primitive)) {
      throw DecodeError("PointField." + fs.name + " is not an unsigned integer of at most 32 bits in the definition");
    }
  }
  for (std::size_t i = 0; i < fields.count; ++i) {
    const Value& f = fields.items[i];
    CloudField c;
    c.name = m.text(f.items[static_cast<std::size_t>(name_i)]);
    const auto offset = static_cast<std::uint64_t>(m.integer(f.items[static_cast<std::size_t>(offset_i)]));
    const std::int64_t datatype = m.integer(f.items[static_cast<std::size_t>(type_i)]);
    const auto type = pointFieldType(datatype);
    if (!type) {
      throw DecodeError("field '" + c.name + "' has datatype " + std::to_string(datatype) + " (1..8 expected)");
    }
    if (offset > point_step || primitiveSize(*type) > point_step - offset) {
      throw DecodeError("field '" + c.name + "' at offset " + std::to_string(offset) + " does not fit in point_step " +
                        std::to_string(point_step));
    }
    c.offset = static_cast<std::size_t>(offset);
    c.type = *type;
    layout.push_back(c);
  }
  auto find = [&](std::initializer_list<const char*> names) -> const CloudField* {
    for (const char* n : names) {
      for (const CloudField& f : layout) {
        if (f.name == n) return &f;
      }
    }
    return nullptr;
  };
  const CloudField *x = find({"x"}), *y = find({"y"}), *z = find({"z"});
  if (!x || !y || !z) throw DecodeError("the cloud has no x, y and z fields");
  const CloudField* intensity = find({"intensity", "reflectivity", "i"});
  const CloudField* time = find({"t", "time", "timestamp", "offset_time"});
  const CloudField* ring = find({"ring", "line"});

  if (width == 0 || height == 0) return scan;
  const std::uint64_t points = checkedMul(width, height, "width x height");
  if (point_step == 0) throw DecodeError("point_step is 0 for " + std::to_string(points) + " points");
  const std::uint64_t row_bytes = checkedMul(width, point_step, "width x point_step");
  const std::uint64_t stride = height > 1 ? row_step : row_bytes;
  if (height > 1 && row_step < row_bytes) {
    throw DecodeError("row_step " + std::to_string(row_step) + " is less than width x point_step " +
                      std::to_string(row_bytes));
  }
  if ((height - 1) > (data.count < row_bytes ? 0 : (data.count - row_bytes) / stride) || data.count < row_bytes) {
    throw DecodeError(std::to_string(height) + " rows of " + std::to_string(width) + " points (point_step " +
                      std::to_string(point_step) + ", row_step " + std::to_string(row_step) + ") need more than the " +
                      std::to_string(data.count) + " bytes of data");
  }
  if (stride == 0) throw DecodeError("row_step is 0 for " + std::to_string(height) + " rows");
  const std::size_t n = static_cast<std::size_t>(points);
  scan.cloud.points.reserve(n);
  if (intensity) scan.cloud.intensity.reserve(n);
  if (time) scan.cloud.time.reserve(n);
  if (ring) scan.ring.reserve(n);
  const std::uint8_t* bytes = m.data() + data.offset;
  auto at = [&](const std::uint8_t* point, const CloudField& f) { return loadNumber(point + f.offset, f.type, big_endian); };
  for (std::uint64_t r = 0; r < height; ++r) {
    const std::uint8_t* row = bytes + r * stride;
    for (std::uint64_t c = 0; c < width; ++c) {
      const std::uint8_t* point = row + c * point_step;
      const Eigen::Vector3d p(at(point, *x), at(point, *y), at(point, *z));
      if (!p.allFinite()) {
        ++scan.dropped_non_finite;
        continue;
      }
      scan.cloud.points.push_back(p);
      if (intensity) scan.cloud.intensity.push_back(static_cast<float>(at(point, *intensity)));
      if (ring) scan.ring.push_back(static_cast<std::uint16_t>(loadInteger(point + ring->offset, ring->type, big_endian)));
      if (time) {
        double t = at(point, *time);
        if (isInteger(time->type) || std::abs(t) > kNanosecondsAbove) t *= 1e-9;
        if (std::abs(t) > kAbsoluteAfter) t -= scan.stamp;
        scan.cloud.time.push_back(t);
      }
    }
  }
  return scan;
}

}  // namespace mapstation::recording::detail
