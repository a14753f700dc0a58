// The fuzz targets (see fuzz_targets.hpp). Every parser we own takes a path, so each input is
// written to a file in a private temporary folder first (on /dev/shm when available, to keep the
// file system out of the way of the fuzzer's speed).
#include "fuzz_targets.hpp"

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <stdexcept>

#include "mapstation/io/error.hpp"
#include "mapstation/io/grid_map_io.hpp"
#include "mapstation/io/imu_io.hpp"
#include "mapstation/io/kitti_bin.hpp"
#include "mapstation/io/laz.hpp"
#include "mapstation/io/point_cloud_io.hpp"
#include "mapstation/io/posegraph_io.hpp"
#include "mapstation/io/scan_poses_io.hpp"
#include "mapstation/io/trajectory_io.hpp"
#include "mapstation/recording/bag.hpp"
#include "mapstation/recording/messages.hpp"
#include "mapstation/session/hdmapping.hpp"
#include "mapstation/session/session.hpp"
#include "mcap_records.hpp"

namespace mapstation::fuzz {
namespace {

namespace fs = std::filesystem;

// One folder per process, removed at exit.
const fs::path& workDir() {
  static const fs::path dir = [] {
    const char* base = ::access("/dev/shm", W_OK) == 0 ? "/dev/shm" : (std::getenv("TMPDIR") ? std::getenv("TMPDIR") : "/tmp");
    std::string templ = std::string(base) + "/mapstation-fuzz-XXXXXX";
    if (!::mkdtemp(templ.data())) throw std::runtime_error("cannot create a temporary folder under " + std::string(base));
    std::atexit([] { std::error_code ec; fs::remove_all(workDir(), ec); });
    return fs::path(templ);
  }();
  return dir;
}

fs::path writeInput(const std::string& name, std::string_view bytes) {
  const fs::path file = workDir() / name;
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out) throw std::runtime_error("cannot write the fuzz input " + file.string());
  return file;
}

std::string_view asText(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

// Runs `parse` and lets only IoError through as "rejected"; the regression test wants to know
// whether an input was rejected, the fuzzer only that nothing else happened.
template <typename F>
void eachRejectable(F&& parse, bool& rejected) {
  try {
    parse();
  } catch (const io::IoError&) {
    rejected = true;
  }
}

// A cloud through the same path as `mapstation info` and every step: header checks, reader,
// NaN filtering, bounds.
void cloudAs(const char* name, const std::uint8_t* data, std::size_t size) {
  const io::CloudFileInfo info = io::describePointCloud(writeInput(name, asText(data, size)));
  (void)info.summary();
}

void fuzzLas(const std::uint8_t* data, std::size_t size) { cloudAs("input.las", data, size); }

// LAZ: the cloud path (header, LASzip VLR, chunk table, chunks on all cores), then the raw
// records on one thread (the same chunks in order).
void fuzzLaz(const std::uint8_t* data, std::size_t size) {
  const fs::path file = writeInput("input.laz", asText(data, size));
  bool rejected = false;
  eachRejectable([&] { (void)io::describePointCloud(file).summary(); }, rejected);
  io::LazReadOptions one;
  one.threads = 1;
  (void)io::readLazRecords(file, one);
  if (rejected) throw io::IoError(file, "", "rejected as a cloud");
}
void fuzzPcd(const std::uint8_t* data, std::size_t size) { cloudAs("input.pcd", data, size); }
void fuzzPly(const std::uint8_t* data, std::size_t size) { cloudAs("input.ply", data, size); }

void fuzzKittiBin(const std::uint8_t* data, std::size_t size) {
  const fs::path file = writeInput("input.bin", asText(data, size));
  bool rejected = false;
  eachRejectable([&] { io::readKittiBin(file, io::KittiBinLayout::Xyz); }, rejected);
  io::readKittiBin(file, io::KittiBinLayout::XyzIntensity);
  if (rejected) throw io::IoError(file, "", "rejected as xyz");
}

void fuzzImu(const std::uint8_t* data, std::size_t size) {
  io::readImu(writeInput("imu.csv", asText(data, size)));
}

// Auto-detection first, then every format forced, then (when the input has a second part) the
// KITTI times file applied to whatever parsed.
void fuzzTrajectory(const std::uint8_t* data, std::size_t size) {
  const auto parts = splitParts(data, size, 2);
  const fs::path file = writeInput("trajectory.txt", parts[0]);
  const fs::path times = writeInput("times.txt", parts[1]);
  bool rejected = false;
  for (auto format : {io::TrajectoryFormat::Tum, io::TrajectoryFormat::Kitti, io::TrajectoryFormat::HdmappingLio,
                      io::TrajectoryFormat::Balm}) {
    eachRejectable([&] { io::readTrajectory(file, format); }, rejected);
  }
  geometry::Trajectory trajectory = io::readTrajectory(file);
  if (parts[1].empty() && !rejected) return;
  io::applyTimestamps(trajectory, times);
  if (rejected) throw io::IoError(file, "", "rejected in one of the forced formats");
}

void fuzzScanPoses(const std::uint8_t* data, std::size_t size) {
  io::readScanPoses(writeInput("poses.reg", asText(data, size)));
}

void fuzzPoseGraph(const std::uint8_t* data, std::size_t size) {
  io::readPoseGraph(writeInput("graph.g2o", asText(data, size)));
}

// A session that loads must also survive its own JSON round trip (what a save then a load does).
void fuzzSessionJson(const std::uint8_t* data, std::size_t size) {
  const session::Session loaded = session::loadSession(writeInput("session.json", asText(data, size)));
  const session::Session again = session::sessionFromJson(session::toJson(loaded), "round trip");
  if (again.scans.size() != loaded.scans.size() || again.loop_closures.size() != loaded.loop_closures.size()) {
    std::abort();  // a loaded session that does not round-trip is a bug, not a bad input
  }
}

// The .mjs, then the two pose files its seeds name (initial_poses.reg, poses.reg).
void fuzzHdmapping(const std::uint8_t* data, std::size_t size) {
  const auto parts = splitParts(data, size, 3);
  writeInput("initial_poses.reg", parts[1]);
  writeInput("poses.reg", parts[2]);
  const session::Session s = session::importHdmappingSession(writeInput("session.mjs", parts[0]));
  (void)session::toJson(s);
}

// The YAML, then the image, written both as map.pgm and map.png (the seeds name one of them).
void fuzzGridMap(const std::uint8_t* data, std::size_t size) {
  const auto parts = splitParts(data, size, 2);
  writeInput("map.pgm", parts[1]);
  writeInput("map.png", parts[1]);
  io::ReadReport report;
  io::GridLoadOptions options;
  options.gray205_as_unknown = size % 2 == 0;
  io::readGridMap(writeInput("map.yaml", parts[0]), &report, options);
}

// One decoded message through the decoder of its topic (every IoError noted, not stopping).
void decodeMessage(const recording::MessageDecoder& decoder, const recording::BagMessage& message, bool& rejected) {
  eachRejectable(
      [&] {
        if (recording::isLidarKind(decoder.kind())) {
          const recording::LidarScan scan = decoder.decodeLidar(message);
          if (!scan.cloud.isConsistent() || (!scan.ring.empty() && scan.ring.size() != scan.cloud.size())) {
            std::abort();  // a decoded scan with fields of other lengths than its points is a bug
          }
        } else if (decoder.kind() == recording::MessageKind::Imu) {
          (void)decoder.decodeImu(message);
        }
      },
      rejected);
}

// A ROS 1 bag: open (index or scan), `info`, then every message read and decoded.
void fuzzRosbag1(const std::uint8_t* data, std::size_t size) {
  const fs::path file = writeInput("input.bag", asText(data, size));
  const auto bag = recording::openBag(file);
  (void)recording::describeBag(*bag);
  bool rejected = false;
  std::vector<std::unique_ptr<recording::MessageDecoder>> decoders(bag->topics().size());
  for (std::size_t i = 0; i < decoders.size(); ++i) {
    eachRejectable([&] { decoders[i] = std::make_unique<recording::MessageDecoder>(bag->topics()[i], file); }, rejected);
  }
  bag->readMessages({}, [&](const recording::BagMessage& m) {
    const auto index = static_cast<std::size_t>(m.topic - bag->topics().data());
    if (index >= decoders.size()) std::abort();  // a message of a topic the reader does not list
    if (decoders[index]) decodeMessage(*decoders[index], m, rejected);
    return true;
  });
  if (rejected) throw io::IoError(file, "", "a topic or message was rejected");
}

// One message on its own: [definition text, separator,] a selector byte, the message bytes. The
// selector picks the type (PointCloud2, CustomMsg, Imu: value % 3), the encoding (ROS 1 or CDR:
// value / 3 % 2) and the Livox driver (value / 6 % 2); without a definition the built-in is used.
void fuzzRosMessage(const std::uint8_t* data, std::size_t size) {
  auto parts = splitParts(data, size, 2);
  std::string definition, bytes = parts[0];
  if (!parts[1].empty()) definition = parts[0], bytes = parts[1];
  if (bytes.empty()) throw io::IoError("message", "", "empty input");
  const auto selector = static_cast<unsigned char>(bytes[0]);
  bytes.erase(0, 1);
  const bool cdr = selector / 3 % 2 == 1;
  recording::BagTopic topic;
  topic.name = "/fuzz";
  topic.encoding = cdr ? recording::MessageEncoding::Cdr : recording::MessageEncoding::Ros1;
  const char* livox = selector / 6 % 2 == 0 ? "livox_ros_driver" : "livox_ros_driver2";
  const std::string ns = cdr ? "/msg/" : "/";
  topic.type = selector % 3 == 0 ? "sensor_msgs" + ns + "PointCloud2"
               : selector % 3 == 1 ? livox + ns + "CustomMsg"
                                   : "sensor_msgs" + ns + "Imu";
  topic.definition = definition;
  const recording::MessageDecoder decoder(topic, "message");
  recording::BagMessage message;
  message.topic = &topic;
  message.data = reinterpret_cast<const std::uint8_t*>(bytes.data());
  message.size = bytes.size();
  bool rejected = false;
  decodeMessage(decoder, message, rejected);
  if (rejected) throw io::IoError("message", "", "rejected");
}

// A ROS 2 bag: `info`, then every message of every topic read and decoded (an IoError of one topic
// or message noted in `rejected`, not stopping).
void readAndDecode(recording::BagReader& bag, bool& rejected) {
  (void)recording::describeBag(bag);
  std::map<std::string, recording::MessageDecoder> decoders;
  for (const recording::BagTopic& t : bag.topics()) {
    eachRejectable([&] { decoders.emplace(t.name, recording::MessageDecoder(t, bag.file())); }, rejected);
  }
  bag.readMessages({}, [&](const recording::BagMessage& m) {
    const auto it = decoders.find(m.topic->name);
    if (it != decoders.end()) decodeMessage(it->second, m, rejected);
    return true;
  });
}

// Small memory limits: libFuzzer's -malloc_limit_mb is 512.
recording::mcap::ReadOptions fuzzLimits() {
  recording::mcap::ReadOptions o;
  o.max_chunk_bytes = 16u << 20;
  o.max_record_bytes = 16u << 20;
  return o;
}

// The record-level reader on every record (CRCs included), then the bag reader on the same bytes.
void fuzzMcap(const std::uint8_t* data, std::size_t size) {
  const fs::path file = writeInput("input.mcap", asText(data, size));
  recording::mcap::MemorySource source(file, std::string(asText(data, size)));
  class Everything : public recording::mcap::Visitor {
    bool wantsAttachmentData() const override { return true; }
  } everything;
  bool rejected = false;
  eachRejectable([&] { recording::mcap::readRecords(source, everything, fuzzLimits()); }, rejected);
  const auto bag = recording::detail::openMcapBag(file, fuzzLimits());
  readAndDecode(*bag, rejected);
  if (rejected) throw io::IoError(file, "", "rejected by the record-level reader or a decoder");
}

// A ROS 2 SQLite3 bag through openBag (read-only SQLite), every row read and decoded.
void fuzzRos2Sqlite(const std::uint8_t* data, std::size_t size) {
  const fs::path file = writeInput("input.db3", asText(data, size));
  const auto bag = recording::openBag(file);
  bool rejected = false;
  readAndDecode(*bag, rejected);
  if (rejected) throw io::IoError(file, "", "a topic or message was rejected");
}

}  // namespace

std::vector<std::string> splitParts(const std::uint8_t* data, std::size_t size, std::size_t count) {
  std::vector<std::string> parts;
  std::string_view rest = asText(data, size);
  while (parts.size() + 1 < count) {
    const std::size_t at = rest.find(kPartSeparator);
    if (at == std::string_view::npos) break;
    parts.emplace_back(rest.substr(0, at));
    rest.remove_prefix(at + kPartSeparator.size());
  }
  parts.emplace_back(rest);
  parts.resize(count);
  return parts;
}

const std::vector<Target>& targets() {
  static const std::vector<Target> all = {
      {"las", fuzzLas},
      {"laz", fuzzLaz},
      {"kitti_bin", fuzzKittiBin},
      {"pcd", fuzzPcd},
      {"ply", fuzzPly},
      {"imu", fuzzImu},
      {"trajectory", fuzzTrajectory},
      {"scan_poses", fuzzScanPoses},
      {"posegraph", fuzzPoseGraph},
      {"session_json", fuzzSessionJson},
      {"hdmapping", fuzzHdmapping},
      {"grid_map", fuzzGridMap},
      {"mcap", fuzzMcap},
      {"ros2_sqlite", fuzzRos2Sqlite},
      {"rosbag1", fuzzRosbag1},
      {"ros_message", fuzzRosMessage},
  };
  return all;
}

const Target* findTarget(const std::string& name) {
  for (const Target& t : targets()) {
    if (name == t.name) return &t;
  }
  return nullptr;
}

}  // namespace mapstation::fuzz
