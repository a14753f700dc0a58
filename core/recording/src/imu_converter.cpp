// sensor_msgs/Imu -> ImuSample, and the header helpers every converter uses.
#include "converters.hpp"

namespace mapstation::recording::detail {

const Value& requireMember(const DecodedMessage& message, const Value& parent, const char* name, const char* path) {
  const Value* v = message.member(parent, name);
  if (!v) throw DecodeError(std::string("the message definition has no field ") + path);
  return *v;
}

double headerStamp(const DecodedMessage& message, std::string* frame_id) {
  const Value& header = requireMember(message, message.root(), "header", "header");
  const Value& stamp = requireMember(message, header, "stamp", "header.stamp");
  if (stamp.kind != Value::Kind::Struct || stamp.items.size() != 2) {
    throw DecodeError("header.stamp is not a time (seconds and nanoseconds)");
  }
  if (frame_id) {
    if (const Value* id = message.member(header, "frame_id")) *frame_id = message.text(*id);
  }
  return stampSeconds(message, stamp);
}

namespace {

Eigen::Vector3d vector3(const DecodedMessage& m, const char* name) {
  const Value& v = requireMember(m, m.root(), name, name);
  Eigen::Vector3d out;
  const char* axes[] = {"x", "y", "z"};
  for (int i = 0; i < 3; ++i) {
    const Value* a = m.member(v, axes[i]);
    if (!a || a->kind != Value::Kind::Primitive || a->is_array) {
      throw DecodeError(std::string(name) + " has no number " + axes[i]);
    }
    out[i] = m.number(*a);
  }
  return out;
}

}  // namespace

geometry::ImuSample convertImu(const DecodedMessage& message) {
  geometry::ImuSample s;
  s.t = headerStamp(message, nullptr);
  s.gyro = vector3(message, "angular_velocity");
  s.acc = vector3(message, "linear_acceleration");
  return s;
}

}  // namespace mapstation::recording::detail
