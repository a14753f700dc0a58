// livox_ros_driver/CustomMsg and livox_ros_driver2/CustomMsg -> LidarScan. The points carry
// offset_time in nanoseconds after `timebase` (ns since the epoch); line becomes the ring.
#include <cmath>

#include "converters.hpp"

namespace mapstation::recording::detail {

LidarScan convertLivoxCustomMsg(const DecodedMessage& message) {
  LidarScan scan;
  const double header_stamp = headerStamp(message, &scan.frame_id);
  const Value& root = message.root();
  const Value* timebase = message.member(root, "timebase");
  const double base = timebase ? static_cast<double>(static_cast<std::uint64_t>(message.integer(*timebase))) * 1e-9 : 0.0;
  scan.stamp = base > 0.0 ? base : header_stamp;
  const Value& points = requireMember(message, root, "points", "points");
  if ((points.kind != Value::Kind::FlatStructArray && points.kind != Value::Kind::StructArray) || !points.spec) {
    throw DecodeError("points is not an array of CustomPoint");
  }
  const MessageSpec& point = *points.spec;
  const int x = point.indexOf("x"), y = point.indexOf("y"), z = point.indexOf("z");
  if (x < 0 || y < 0 || z < 0) throw DecodeError("CustomPoint has no x, y and z fields");
  const int offset_time = point.indexOf("offset_time"), reflectivity = point.indexOf("reflectivity");
  const int line = point.indexOf("line");
  const std::size_t n = points.count;
  scan.cloud.points.reserve(n);
  if (reflectivity >= 0) scan.cloud.intensity.reserve(n);
  if (offset_time >= 0) scan.cloud.time.reserve(n);
  if (line >= 0) scan.ring.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d p(message.elementNumber(points, i, x), message.elementNumber(points, i, y),
                            message.elementNumber(points, i, z));
    if (!p.allFinite()) {
      ++scan.dropped_non_finite;
      continue;
    }
    scan.cloud.points.push_back(p);
    if (reflectivity >= 0) scan.cloud.intensity.push_back(static_cast<float>(message.elementNumber(points, i, reflectivity)));
    if (offset_time >= 0) scan.cloud.time.push_back(message.elementNumber(points, i, offset_time) * 1e-9);
    if (line >= 0) scan.ring.push_back(static_cast<std::uint16_t>(message.elementNumber(points, i, line)));
  }
  return scan;
}

}  // namespace mapstation::recording::detail
