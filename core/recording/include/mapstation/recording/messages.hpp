#pragma once
// Decoding the messages MapStation uses from a bag's bytes, with no ROS message package: the
// field layout comes from the message definition the bag stores (or a built-in definition of
// the standard type when the bag stores none), and the bytes are read as ROS 1 serialization or
// CDR (ROS 2) as the topic says.
//
// Types: sensor_msgs/PointCloud2 (any field layout: x y z as float32 or float64, intensity /
// reflectivity, per-point time named t, time, timestamp or offset_time, ring),
// livox_ros_driver/CustomMsg and livox_ros_driver2/CustomMsg, sensor_msgs/Imu.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "mapstation/geometry/point_cloud.hpp"
#include "mapstation/geometry/trajectory.hpp"
#include "mapstation/recording/bag.hpp"

namespace mapstation::recording {

enum class MessageKind { PointCloud2, LivoxCustomMsg, Imu, Other };
// From the type name, ROS 1 ("sensor_msgs/PointCloud2") or ROS 2 ("sensor_msgs/msg/PointCloud2").
MessageKind messageKind(const std::string& type);
bool isLidarKind(MessageKind kind);  // PointCloud2 or a Livox CustomMsg

// One LiDAR message as a scan.
struct LidarScan {
  double stamp = 0.0;     // header.stamp in seconds (Livox CustomMsg: its timebase when set)
  std::string frame_id;   // header.frame_id
  // Points in the message's frame; intensity when the message has one (Livox: reflectivity);
  // `cloud.time` = per-point time in seconds relative to `stamp` when the message has a
  // per-point time field (absolute times are made relative, nanosecond offsets converted).
  geometry::PointCloud cloud;
  std::vector<std::uint16_t> ring;  // per point when the message has a ring / line field
  std::size_t dropped_non_finite = 0;
};

// Decodes one topic's messages; built once per topic (it parses the definition once).
class MessageDecoder {
 public:
  // Fails with io::IoError (naming `bag_file`) when the topic's definition cannot be parsed or
  // lacks what its kind needs (e.g. a PointCloud2 without x y z fields is reported per message).
  MessageDecoder(const BagTopic& topic, const std::filesystem::path& bag_file);
  ~MessageDecoder();
  MessageDecoder(MessageDecoder&&) noexcept;
  MessageDecoder& operator=(MessageDecoder&&) noexcept;

  MessageKind kind() const;
  // For a PointCloud2 / CustomMsg topic. Fails with io::IoError naming the file, the topic and
  // the message location when the bytes do not hold what the definition says.
  LidarScan decodeLidar(const BagMessage& message) const;
  // For a sensor_msgs/Imu topic: t = header.stamp, gyro = angular_velocity, acc = linear_acceleration.
  geometry::ImuSample decodeImu(const BagMessage& message) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mapstation::recording
