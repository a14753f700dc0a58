// ROS seeds (see ros_seeds.hpp).
#include "ros_seeds.hpp"

#include <cstdint>
#include <cstring>
#include <map>

#include "fuzz_targets.hpp"

namespace mapstation::fuzz {
namespace {

// A message in ROS 1 serialization (cdr = false) or little-endian CDR.
class Message {
 public:
  explicit Message(bool cdr) : cdr_(cdr) {
    if (cdr) bytes_ = std::string("\0\1\0\0", 4);
  }
  template <typename T>
  Message& put(T v) {
    if (cdr_) {
      while ((bytes_.size() - 4) % sizeof(T) != 0) bytes_.push_back('\0');
    }
    char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    bytes_.append(b, sizeof(T));
    return *this;
  }
  Message& str(const std::string& s) {
    put<std::uint32_t>(static_cast<std::uint32_t>(s.size() + (cdr_ ? 1 : 0)));
    bytes_ += s;
    if (cdr_) bytes_.push_back('\0');
    return *this;
  }
  Message& header(const std::string& frame) {
    if (!cdr_) put<std::uint32_t>(1);
    return put<std::uint32_t>(1700000000).put<std::uint32_t>(5000).str(frame);
  }
  const std::string& bytes() const { return bytes_; }

 private:
  bool cdr_;
  std::string bytes_;
};

std::string pointCloud2(bool cdr) {
  Message m(cdr);
  m.header("os").put<std::uint32_t>(1).put<std::uint32_t>(3).put<std::uint32_t>(4);
  const char* names[] = {"x", "y", "z", "t"};
  for (std::uint32_t i = 0; i < 4; ++i) m.str(names[i]).put<std::uint32_t>(4 * i).put<std::uint8_t>(i < 3 ? 7 : 6).put<std::uint32_t>(1);
  m.put<std::uint8_t>(0).put<std::uint32_t>(16).put<std::uint32_t>(48).put<std::uint32_t>(48);
  for (int p = 0; p < 3; ++p) m.put<float>(1.0f + p).put<float>(2.0f).put<float>(-0.5f).put<std::uint32_t>(1000u * p);
  return m.put<std::uint8_t>(1).bytes();
}

std::string customMsg(bool cdr) {
  Message m(cdr);
  m.header("livox").put<std::uint64_t>(1700000000000000000ull).put<std::uint32_t>(2).put<std::uint8_t>(1);
  m.put<std::uint8_t>(0).put<std::uint8_t>(0).put<std::uint8_t>(0).put<std::uint32_t>(2);
  for (int p = 0; p < 2; ++p) {
    m.put<std::uint32_t>(100u * p).put<float>(1.0f).put<float>(2.0f * p).put<float>(3.0f);
    m.put<std::uint8_t>(50).put<std::uint8_t>(0x10).put<std::uint8_t>(static_cast<std::uint8_t>(p));
  }
  return m.bytes();
}

std::string imu(bool cdr) {
  Message m(cdr);
  m.header("imu");
  for (int i = 0; i < 4 + 9 + 3 + 9 + 3 + 9; ++i) m.put<double>(0.1 * i);
  return m.bytes();
}

// --- ROS 1 bag records -----------------------------------------------------------------------

std::string u32(std::uint32_t v) { return std::string(reinterpret_cast<const char*>(&v), 4); }
std::string u64(std::uint64_t v) { return std::string(reinterpret_cast<const char*>(&v), 8); }

std::string fields(const std::map<std::string, std::string>& f) {
  std::string out;
  for (const auto& [name, value] : f) out += u32(static_cast<std::uint32_t>(name.size() + 1 + value.size())) + name + "=" + value;
  return out;
}

std::string record(const std::map<std::string, std::string>& header, const std::string& data) {
  const std::string h = fields(header);
  return u32(static_cast<std::uint32_t>(h.size())) + h + u32(static_cast<std::uint32_t>(data.size())) + data;
}

struct Topic {
  const char* name;
  const char* type;
  std::string message;
};

std::string bag(bool indexed) {
  const std::vector<Topic> topics = {{"/points", "sensor_msgs/PointCloud2", pointCloud2(false)},
                                     {"/livox/lidar", "livox_ros_driver/CustomMsg", customMsg(false)},
                                     {"/imu", "sensor_msgs/Imu", imu(false)}};
  std::string connections, chunk_records;
  for (std::uint32_t c = 0; c < topics.size(); ++c) {
    const std::string conn = record({{"op", "\x07"}, {"conn", u32(c)}, {"topic", topics[c].name}},
                                    fields({{"topic", topics[c].name}, {"type", topics[c].type}, {"md5sum", "*"}}));
    connections += conn;
    chunk_records += conn + record({{"op", "\x02"}, {"conn", u32(c)}, {"time", u32(1700000000) + u32(c)}}, topics[c].message);
  }
  const std::string magic = "#ROSBAG V2.0\n";
  auto header = [&](std::uint64_t index_pos) {
    std::string r = record({{"op", "\x03"}, {"index_pos", u64(index_pos)}, {"conn_count", u32(indexed ? 3 : 0)},
                            {"chunk_count", u32(indexed ? 1 : 0)}},
                           "");
    // rosbag pads the bag header record to 4096 bytes; a short pad keeps the seed small.
    return r.substr(0, r.size() - 4) + u32(64) + std::string(64, ' ');
  };
  const std::size_t chunk_pos = magic.size() + header(0).size();
  std::string body = record({{"op", "\x05"}, {"compression", "none"}, {"size", u32(static_cast<std::uint32_t>(chunk_records.size()))}},
                            chunk_records);
  for (std::uint32_t c = 0; c < topics.size(); ++c) {
    body += record({{"op", "\x04"}, {"ver", u32(1)}, {"conn", u32(c)}, {"count", u32(1)}},
                   u32(1700000000) + u32(c) + u32(0));
  }
  const std::uint64_t index_pos = chunk_pos + body.size();
  std::string index = connections;
  std::string counts;
  for (std::uint32_t c = 0; c < topics.size(); ++c) counts += u32(c) + u32(1);
  index += record({{"op", "\x06"}, {"ver", u32(1)}, {"chunk_pos", u64(chunk_pos)}, {"start_time", u32(1700000000) + u32(0)},
                   {"end_time", u32(1700000000) + u32(2)}, {"count", u32(3)}},
                  counts);
  return magic + header(indexed ? index_pos : 0) + body + (indexed ? index : "");
}

}  // namespace

std::vector<std::pair<std::string, std::string>> rosbag1Seeds() {
  return {{"seed_indexed.bag", bag(true)}, {"seed_unindexed.bag", bag(false)}};
}

// ros_message inputs: the selector byte (see fuzzRosMessage), then the message.
std::vector<std::pair<std::string, std::string>> rosMessageSeeds() {
  std::vector<std::pair<std::string, std::string>> seeds;
  for (bool cdr : {false, true}) {
    const char encoding = cdr ? 1 : 0;
    const std::string suffix = cdr ? "_cdr" : "_ros1";
    seeds.push_back({"seed_pointcloud2" + suffix, std::string(1, char(0 + 3 * encoding)) + pointCloud2(cdr)});
    seeds.push_back({"seed_custommsg" + suffix, std::string(1, char(1 + 3 * encoding)) + customMsg(cdr)});
    seeds.push_back({"seed_imu" + suffix, std::string(1, char(2 + 3 * encoding)) + imu(cdr)});
  }
  return seeds;
}

}  // namespace mapstation::fuzz
