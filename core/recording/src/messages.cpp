// Placeholder until the message decoders are built: says so and fails.
#include "mapstation/recording/messages.hpp"

#include "mapstation/io/error.hpp"

namespace mapstation::recording {

MessageKind messageKind(const std::string& type) {
  auto ends = [&](const char* name) {
    const std::string n = name;
    return type.size() >= n.size() && type.compare(type.size() - n.size(), n.size(), n) == 0;
  };
  if (ends("sensor_msgs/PointCloud2") || ends("sensor_msgs/msg/PointCloud2")) return MessageKind::PointCloud2;
  if (ends("livox_ros_driver/CustomMsg") || ends("livox_ros_driver/msg/CustomMsg") ||
      ends("livox_ros_driver2/CustomMsg") || ends("livox_ros_driver2/msg/CustomMsg")) {
    return MessageKind::LivoxCustomMsg;
  }
  if (ends("sensor_msgs/Imu") || ends("sensor_msgs/msg/Imu")) return MessageKind::Imu;
  return MessageKind::Other;
}

bool isLidarKind(MessageKind kind) { return kind == MessageKind::PointCloud2 || kind == MessageKind::LivoxCustomMsg; }

struct MessageDecoder::Impl {
  MessageKind kind = MessageKind::Other;
  std::filesystem::path file;
};

MessageDecoder::MessageDecoder(const BagTopic& topic, const std::filesystem::path& bag_file)
    : impl_(std::make_unique<Impl>()) {
  impl_->kind = messageKind(topic.type);
  impl_->file = bag_file;
}
MessageDecoder::~MessageDecoder() = default;
MessageDecoder::MessageDecoder(MessageDecoder&&) noexcept = default;
MessageDecoder& MessageDecoder::operator=(MessageDecoder&&) noexcept = default;

MessageKind MessageDecoder::kind() const { return impl_->kind; }

LidarScan MessageDecoder::decodeLidar(const BagMessage&) const {
  io::fail(impl_->file, "decoding LiDAR messages is not built yet");
}

geometry::ImuSample MessageDecoder::decodeImu(const BagMessage&) const {
  io::fail(impl_->file, "decoding IMU messages is not built yet");
}

}  // namespace mapstation::recording
