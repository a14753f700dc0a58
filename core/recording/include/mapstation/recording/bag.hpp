#pragma once
// Reading robot recordings: ROS 1 bags (.bag), ROS 2 bags in SQLite3 (.db3) or MCAP (.mcap)
// storage, or a ROS 2 bag folder (metadata.yaml beside its storage file). Every format gives the
// same thing: the topics with their types and message definitions, and the raw bytes of each
// message. Decoding those bytes into scans and IMU samples is messages.hpp.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace mapstation::recording {

enum class BagFormat { Ros1, Ros2Sqlite, Ros2Mcap };
const char* bagFormatName(BagFormat format);  // "ROS 1 bag", "ROS 2 bag (SQLite3)", "ROS 2 bag (MCAP)"

// How a topic's message bytes are serialized.
enum class MessageEncoding { Ros1, Cdr };

struct BagTopic {
  std::string name;  // e.g. "/livox/lidar"
  // As the bag names it: "sensor_msgs/PointCloud2" (ROS 1) or "sensor_msgs/msg/PointCloud2" (ROS 2).
  std::string type;
  MessageEncoding encoding = MessageEncoding::Ros1;
  // The kind of bag the topic is in (set by the readers); it says how BagMessage::location counts:
  // a row id in SQLite3 bags, a byte offset in the others.
  BagFormat format = BagFormat::Ros1;
  // The message definition text the bag stores (ROS 1 connection header `message_definition`,
  // MCAP `ros2msg` schema data, with the definitions it depends on after "=====" lines); empty
  // when the bag stores none (SQLite3 bags before Jazzy): decoders then use a built-in one.
  std::string definition;
  std::uint64_t message_count = 0;
  // Receive (log) times of the first and last message, nanoseconds since the epoch; 0 when empty.
  std::int64_t first_time_ns = 0, last_time_ns = 0;
};

// One message, valid only during the callback that receives it.
struct BagMessage {
  const BagTopic* topic = nullptr;
  std::int64_t log_time_ns = 0;  // when the recorder received it
  const std::uint8_t* data = nullptr;
  std::size_t size = 0;
  // Where its record (or the chunk holding it) starts in the file, for error messages; for
  // SQLite3 bags the row id of the message.
  std::uint64_t location = 0;
};

class BagReader {
 public:
  virtual ~BagReader() = default;
  virtual BagFormat format() const = 0;
  // The storage file read (for a ROS 2 bag folder, the .db3 / .mcap inside it).
  virtual const std::filesystem::path& file() const = 0;
  virtual const std::vector<BagTopic>& topics() const = 0;
  // What the reader noticed and tolerated (a ROS 1 bag without its index, so scanned; a recording
  // cut off at the end); describeBag prints them.
  virtual std::vector<std::string> warnings() const { return {}; }
  // Every message on `topic_names` (all topics when empty), in the order stored (recorders store
  // near log-time order; consumers that need strict order sort by stamp). `visit` returns false
  // to stop early. Fails with io::IoError naming the file and the offset / chunk / row of a
  // truncated or corrupt record.
  virtual void readMessages(const std::vector<std::string>& topic_names,
                            const std::function<bool(const BagMessage&)>& visit) = 0;
};

// Whether `path` is a recording openBag reads: a file starting with a bag's magic bytes, or a
// folder holding metadata.yaml or one .db3 / .mcap file.
bool looksLikeBag(const std::filesystem::path& path);

// Opens a recording, detecting the format from its first bytes (not the extension). Reads the
// topic list (ROS 1: connection records and, when present, the index; MCAP: the summary section
// or, without one, a scan of the records; SQLite3: the topics table and message counts). Fails
// with io::IoError naming the file and the problem.
std::unique_ptr<BagReader> openBag(const std::filesystem::path& path);

// What `mapstation info FILE.bag` prints: format, file, time span, then a line per topic with
// its type, message count and rate.
std::string describeBag(const BagReader& bag);

}  // namespace mapstation::recording
