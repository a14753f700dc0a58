// MessageDecoder: one topic's definition parsed once, each message decoded along it and
// converted (converters.hpp); every failure becomes an io::IoError naming the bag, the topic and
// the message location.
#include "mapstation/recording/messages.hpp"

#include "converters.hpp"
#include "mapstation/io/error.hpp"
#include "message_definition.hpp"
#include "message_value.hpp"

namespace mapstation::recording {

MessageKind messageKind(const std::string& type) {
  const std::string t = detail::normalizedTypeName(type);
  if (t == "sensor_msgs/PointCloud2") return MessageKind::PointCloud2;
  if (t == "livox_ros_driver/CustomMsg" || t == "livox_ros_driver2/CustomMsg") return MessageKind::LivoxCustomMsg;
  if (t == "sensor_msgs/Imu") return MessageKind::Imu;
  return MessageKind::Other;
}

bool isLidarKind(MessageKind kind) { return kind == MessageKind::PointCloud2 || kind == MessageKind::LivoxCustomMsg; }

struct MessageDecoder::Impl {
  MessageKind kind = MessageKind::Other;
  std::filesystem::path file;
  std::string topic, type;
  MessageEncoding encoding = MessageEncoding::Ros1;
  BagFormat format = BagFormat::Ros1;
  std::unique_ptr<detail::MessageRegistry> types;

  std::string where(const BagMessage& message) const {
    // SQLite3 bags locate a message by row id, the others by byte offset.
    const char* unit = format == BagFormat::Ros2Sqlite ? "row " : "byte ";
    return "topic " + topic + ", message at " + unit + std::to_string(message.location);
  }

  detail::DecodedMessage decode(const BagMessage& message) const {
    try {
      return detail::DecodedMessage(message.data, message.size, encoding, types->top());
    } catch (const detail::DecodeError& e) {
      throw io::IoError(file, where(message), std::string(e.what()) + " (" + type + ")");
    }
  }
};

MessageDecoder::MessageDecoder(const BagTopic& topic, const std::filesystem::path& bag_file)
    : impl_(std::make_unique<Impl>()) {
  impl_->kind = messageKind(topic.type);
  impl_->file = bag_file;
  impl_->topic = topic.name;
  impl_->type = topic.type;
  impl_->encoding = topic.encoding;
  impl_->format = topic.format;
  if (impl_->kind == MessageKind::Other) return;  // nothing to decode
  const auto flavor = topic.encoding == MessageEncoding::Cdr ? detail::Flavor::Ros2 : detail::Flavor::Ros1;
  try {
    impl_->types = std::make_unique<detail::MessageRegistry>(topic.type, topic.definition, flavor);
  } catch (const std::invalid_argument& e) {
    throw io::IoError(bag_file, "topic " + topic.name, std::string("the message definition of ") + topic.type +
                                                           " cannot be used: " + e.what());
  }
}
MessageDecoder::~MessageDecoder() = default;
MessageDecoder::MessageDecoder(MessageDecoder&&) noexcept = default;
MessageDecoder& MessageDecoder::operator=(MessageDecoder&&) noexcept = default;

MessageKind MessageDecoder::kind() const { return impl_->kind; }

LidarScan MessageDecoder::decodeLidar(const BagMessage& message) const {
  if (!isLidarKind(impl_->kind)) {
    throw io::IoError(impl_->file, "topic " + impl_->topic, impl_->type + " is not a LiDAR message type");
  }
  const detail::DecodedMessage decoded = impl_->decode(message);
  try {
    return impl_->kind == MessageKind::PointCloud2 ? detail::convertPointCloud2(decoded)
                                                    : detail::convertLivoxCustomMsg(decoded);
  } catch (const detail::DecodeError& e) {
    throw io::IoError(impl_->file, impl_->where(message), std::string(e.what()) + " (" + impl_->type + ")");
  }
}

geometry::ImuSample MessageDecoder::decodeImu(const BagMessage& message) const {
  if (impl_->kind != MessageKind::Imu) {
    throw io::IoError(impl_->file, "topic " + impl_->topic, impl_->type + " is not sensor_msgs/Imu");
  }
  const detail::DecodedMessage decoded = impl_->decode(message);
  try {
    return detail::convertImu(decoded);
  } catch (const detail::DecodeError& e) {
    throw io::IoError(impl_->file, impl_->where(message), std::string(e.what()) + " (" + impl_->type + ")");
  }
}

}  // namespace mapstation::recording
