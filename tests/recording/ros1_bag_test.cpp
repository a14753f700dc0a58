// The ROS 1 bag reader on bags written by the rosbag Python package Debian ships (an independent
// writer; write_ros1_bags.py, run with /usr/bin/python3): every compression, bags without an
// index, every value checked against the script's expected.json; then damaged copies.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "mapstation/io/error.hpp"
#include "mapstation/recording/bag.hpp"
#include "mapstation/recording/messages.hpp"
#include "test_data.hpp"

namespace fs = std::filesystem;
using mapstation::io::IoError;
using namespace mapstation::recording;

namespace {

// The Python with Debian's rosbag (the PATH python3 may be another one); MAPSTATION_ROS1_PYTHON
// overrides it (e.g. to see the skip).
std::string python() {
  const char* env = std::getenv("MAPSTATION_ROS1_PYTHON");
  return env && *env ? env : "/usr/bin/python3";
}

// The bags, written once per test run; empty when the writer is unavailable.
struct Written {
  fs::path dir;
  nlohmann::json expected;
  std::string problem;  // why there are no bags
};

const Written& written() {
  static const Written w = [] {
    Written out;
    const std::string probe = python() + " -c 'import rosbag, genpy.dynamic, sensor_msgs.msg, roslz4' 2>/dev/null";
    if (std::system(probe.c_str()) != 0) {
      out.problem = python() +
                    " cannot import rosbag / genpy / sensor_msgs / roslz4 (apt-get install python3-rosbag "
                    "python3-sensor-msgs python3-genpy python3-roslz4)";
      return out;
    }
    out.dir = mapstation::test::freshTempDir("recording_ros1_bags");
    const std::string run = python() + " '" + ROS1_BAG_WRITER + "' '" + out.dir.string() + "'";
    if (std::system(run.c_str()) != 0) {
      out.problem = "the bag writer failed: " + run;
      return out;
    }
    std::ifstream in(out.dir / "expected.json");
    out.expected = nlohmann::json::parse(in);
    return out;
  }();
  return w;
}

#define BAGS_OR_SKIP()                                                                    \
  do {                                                                                    \
    if (!written().problem.empty()) {                                                     \
      if (mapstation::test::sharedDataRequired()) FAIL() << written().problem;            \
      GTEST_SKIP() << written().problem;                                                  \
    }                                                                                     \
  } while (0)

fs::path bag(const std::string& name) { return written().dir / name; }

const BagTopic* topicNamed(const BagReader& reader, const std::string& name) {
  for (const BagTopic& t : reader.topics()) {
    if (t.name == name) return &t;
  }
  return nullptr;
}

// Reads every message, decodes it, and checks it against expected.json's n-th message.
std::size_t checkAllMessages(BagReader& reader, std::size_t limit = SIZE_MAX) {
  const auto& expected = written().expected["messages"];
  std::map<std::string, MessageDecoder> decoders;
  for (const BagTopic& t : reader.topics()) decoders.emplace(t.name, MessageDecoder(t, reader.file()));
  std::size_t n = 0;
  reader.readMessages({}, [&](const BagMessage& m) {
    EXPECT_LT(n, expected.size());
    if (n >= expected.size() || n >= limit) return false;
    const auto& e = expected[n];
    const std::string where = reader.file().filename().string() + " message " + std::to_string(n);
    EXPECT_EQ(m.topic->name, e["topic"].get<std::string>()) << where;
    EXPECT_EQ(m.log_time_ns, e["log_time_ns"].get<std::int64_t>()) << where;
    EXPECT_GT(m.location, 0u);
    const MessageDecoder& decoder = decoders.at(m.topic->name);
    const auto& x = e["expected"];
    if (isLidarKind(decoder.kind())) {
      const LidarScan scan = decoder.decodeLidar(m);
      EXPECT_NEAR(scan.stamp, x["stamp"].get<double>(), 1e-6) << where;
      EXPECT_EQ(scan.frame_id, x["frame_id"].get<std::string>()) << where;
      EXPECT_EQ(scan.dropped_non_finite, x["dropped"].get<std::size_t>()) << where;
      const auto& points = x["points"];
      EXPECT_EQ(scan.cloud.size(), points.size()) << where;
      const bool with_time = !points.empty() && points[0].contains("time");
      EXPECT_EQ(scan.cloud.hasTime(), with_time) << where;
      EXPECT_EQ(scan.cloud.hasIntensity(), !points.empty() && points[0].contains("intensity")) << where;
      for (std::size_t i = 0; i < std::min(points.size(), scan.cloud.size()); ++i) {
        const auto& p = points[i];
        for (int k = 0; k < 3; ++k) EXPECT_DOUBLE_EQ(scan.cloud.points[i][k], p["xyz"][k].get<double>()) << where << " point " << i;
        if (p.contains("intensity")) {
          EXPECT_FLOAT_EQ(scan.cloud.intensity[i], p["intensity"].get<float>()) << where;
        }
        if (p.contains("time")) {
          EXPECT_NEAR(scan.cloud.time[i], p["time"].get<double>(), 1e-9) << where << " point " << i;
        }
        if (p.contains("ring")) {
          EXPECT_EQ(scan.ring.at(i), p["ring"].get<int>()) << where;
        }
      }
    } else if (decoder.kind() == MessageKind::Imu) {
      const auto s = decoder.decodeImu(m);
      EXPECT_NEAR(s.t, x["t"].get<double>(), 1e-6) << where;
      for (int k = 0; k < 3; ++k) {
        EXPECT_DOUBLE_EQ(s.gyro[k], x["gyro"][k].get<double>()) << where;
        EXPECT_DOUBLE_EQ(s.acc[k], x["acc"][k].get<double>()) << where;
      }
    } else {
      EXPECT_EQ(decoder.kind(), MessageKind::Other);
    }
    ++n;
    return true;
  });
  return n;
}

class Compressions : public ::testing::TestWithParam<const char*> {};

TEST_P(Compressions, TopicsCountsAndEveryValue) {
  BAGS_OR_SKIP();
  const auto reader = openBag(bag(std::string("clouds_") + GetParam() + ".bag"));
  EXPECT_EQ(reader->format(), BagFormat::Ros1);
  EXPECT_TRUE(reader->warnings().empty());
  ASSERT_EQ(reader->topics().size(), 6u);
  const std::map<std::string, std::pair<std::string, std::uint64_t>> want = {
      {"/os/points", {"sensor_msgs/PointCloud2", 6}}, {"/points_xyz", {"sensor_msgs/PointCloud2", 6}},
      {"/velodyne_points", {"sensor_msgs/PointCloud2", 6}}, {"/livox/lidar", {"livox_ros_driver/CustomMsg", 6}},
      {"/imu", {"sensor_msgs/Imu", 18}}, {"/chatter", {"std_msgs/String", 6}}};
  const auto& expected = written().expected["messages"];
  for (const auto& [name, type_count] : want) {
    const BagTopic* t = topicNamed(*reader, name);
    ASSERT_TRUE(t) << name;
    EXPECT_EQ(t->type, type_count.first);
    EXPECT_EQ(t->message_count, type_count.second) << name;
    EXPECT_EQ(t->encoding, MessageEncoding::Ros1);
    EXPECT_FALSE(t->definition.empty()) << name;
    // Exact times, from the index data records after the topic's first and last chunks.
    std::int64_t first = INT64_MAX, last = 0;
    for (const auto& m : expected) {
      if (m["topic"] != name) continue;
      first = std::min(first, m["log_time_ns"].get<std::int64_t>());
      last = std::max(last, m["log_time_ns"].get<std::int64_t>());
    }
    EXPECT_EQ(t->first_time_ns, first) << name;
    EXPECT_EQ(t->last_time_ns, last) << name;
  }
  EXPECT_EQ(checkAllMessages(*reader), expected.size());
  const std::string info = describeBag(*reader);
  EXPECT_NE(info.find("ROS 1 bag"), std::string::npos) << info;
  EXPECT_NE(info.find("/livox/lidar  livox_ros_driver/CustomMsg  6 messages"), std::string::npos) << info;
}

TEST_P(Compressions, TopicFilterAndEarlyStop) {
  BAGS_OR_SKIP();
  const auto reader = openBag(bag(std::string("clouds_") + GetParam() + ".bag"));
  std::size_t imu = 0;
  reader->readMessages({"/imu"}, [&](const BagMessage& m) {
    EXPECT_EQ(m.topic->name, "/imu");
    ++imu;
    return true;
  });
  EXPECT_EQ(imu, 18u);
  std::size_t seen = 0;
  reader->readMessages({}, [&](const BagMessage&) { return ++seen < 3; });
  EXPECT_EQ(seen, 3u);
  std::size_t none = 0;
  reader->readMessages({"/no/such/topic"}, [&](const BagMessage&) { return ++none > 0; });
  EXPECT_EQ(none, 0u);
}

INSTANTIATE_TEST_SUITE_P(Ros1, Compressions, ::testing::Values("none", "bz2", "lz4"));

TEST(Ros1Bag, CutBeforeItsIndexIsScanned) {
  BAGS_OR_SKIP();
  const auto reader = openBag(bag("unindexed_cut.bag"));
  ASSERT_EQ(reader->warnings().size(), 1u);
  EXPECT_NE(reader->warnings()[0].find("cut off before its index"), std::string::npos) << reader->warnings()[0];
  EXPECT_NE(describeBag(*reader).find("warning: the bag was cut off"), std::string::npos);
  EXPECT_EQ(topicNamed(*reader, "/imu")->message_count, 18u);
  const auto& expected = written().expected["messages"];
  // Scanned times are exact.
  EXPECT_EQ(topicNamed(*reader, "/os/points")->first_time_ns, expected[0]["log_time_ns"].get<std::int64_t>());
  EXPECT_EQ(checkAllMessages(*reader), expected.size());
}

TEST(Ros1Bag, NeverClosedRecordingIsScanned) {
  BAGS_OR_SKIP();
  for (const auto& [name, count_key] : {std::pair{"unindexed_open.bag", "open_messages"}, {"unindexed_crash.bag", "crash_messages"}}) {
    const auto reader = openBag(bag(name));
    ASSERT_FALSE(reader->warnings().empty()) << name;
    EXPECT_NE(reader->warnings()[0].find("no index"), std::string::npos) << reader->warnings()[0];
    const auto count = written().expected[count_key].get<std::size_t>();
    std::uint64_t listed = 0;
    for (const BagTopic& t : reader->topics()) listed += t.message_count;
    EXPECT_EQ(listed, count) << name;
    EXPECT_EQ(checkAllMessages(*reader), count) << name;
  }
}

TEST(Ros1Bag, MessageShorterThanItsDefinition) {
  BAGS_OR_SKIP();
  const auto reader = openBag(bag("short.bag"));
  std::size_t errors = 0;
  reader->readMessages({}, [&](const BagMessage& m) {
    const MessageDecoder decoder(*m.topic, reader->file());
    try {
      if (decoder.kind() == MessageKind::Imu) decoder.decodeImu(m);
      else decoder.decodeLidar(m);
    } catch (const IoError& e) {
      ++errors;
      const std::string what = e.what();
      EXPECT_NE(what.find("short.bag"), std::string::npos) << what;
      EXPECT_NE(what.find("topic " + m.topic->name), std::string::npos) << what;
      EXPECT_NE(what.find("message at byte " + std::to_string(m.location)), std::string::npos) << what;
    }
    return true;
  });
  EXPECT_EQ(errors, 2u);
}

// --- damaged copies -----------------------------------------------------------------------------

std::string slurp(const fs::path& f) { return mapstation::io::readWholeFile(f); }

fs::path writeCopy(const std::string& name, const std::string& bytes) {
  const fs::path out = mapstation::test::freshTempDir("recording_ros1_damaged_" + name) / name;
  std::ofstream(out, std::ios::binary) << bytes;
  return out;
}

std::uint32_t u32At(const std::string& b, std::size_t at) {
  std::uint32_t v;
  std::memcpy(&v, b.data() + at, 4);
  return v;
}
void putU32(std::string& b, std::size_t at, std::uint32_t v) { std::memcpy(b.data() + at, &v, 4); }

// The first chunk record: its offset, and where its header length, data length and data are.
struct FirstChunk {
  std::size_t record, data_len_at, data;
};
FirstChunk firstChunk(const std::string& b) {
  const std::size_t header_record = 13;
  const std::size_t after_header = header_record + 4 + u32At(b, header_record);
  const std::size_t record = after_header + 4 + u32At(b, after_header);
  const std::size_t data_len_at = record + 4 + u32At(b, record);
  return {record, data_len_at, data_len_at + 4};
}

// Opens and reads everything; returns the IoError's text, or "" when all went through.
std::string openAndRead(const fs::path& file, std::size_t* messages = nullptr, std::vector<std::string>* warnings = nullptr) {
  try {
    auto reader = openBag(file);
    if (warnings) *warnings = reader->warnings();
    std::size_t n = 0;
    reader->readMessages({}, [&](const BagMessage&) { return ++n > 0; });
    if (messages) *messages = n;
    return "";
  } catch (const IoError& e) {
    return e.what();
  }
}

TEST(Ros1Bag, TruncatedAtSeveralOffsets) {
  BAGS_OR_SKIP();
  const std::string full = slurp(bag("clouds_lz4.bag"));
  const std::size_t total = written().expected["messages"].size();
  // In the version line, the bag header record: errors at open.
  for (std::size_t cut : {std::size_t(5), std::size_t(13), std::size_t(20), std::size_t(2000)}) {
    const std::string what = openAndRead(writeCopy("cut.bag", full.substr(0, cut)));
    EXPECT_FALSE(what.empty()) << "cut at " << cut;
    EXPECT_NE(what.find("cut.bag"), std::string::npos) << what;
    EXPECT_NE(what.find("byte"), std::string::npos) << what;
  }
  // In the chunks: a recording cut off, read up to the cut with a warning naming the byte.
  const FirstChunk chunk = firstChunk(full);
  for (std::size_t cut : {chunk.data + 10, full.size() / 3, full.size() / 2}) {
    std::size_t n = 0;
    std::vector<std::string> warnings;
    const std::string what = openAndRead(writeCopy("cut.bag", full.substr(0, cut)), &n, &warnings);
    EXPECT_EQ(what, "") << "cut at " << cut;
    EXPECT_LT(n, total) << "cut at " << cut;
    ASSERT_EQ(warnings.size(), 2u) << "cut at " << cut;
    EXPECT_NE(warnings[1].find("ends inside a record at byte"), std::string::npos) << warnings[1];
  }
  // In the index: the chunks are scanned, every message is there.
  std::size_t n = 0;
  std::vector<std::string> warnings;
  EXPECT_EQ(openAndRead(writeCopy("cut.bag", full.substr(0, full.size() - 10)), &n, &warnings), "");
  EXPECT_EQ(n, total);
  ASSERT_FALSE(warnings.empty());
  EXPECT_NE(warnings[0].find("index"), std::string::npos) << warnings[0];
}

TEST(Ros1Bag, CorruptChunks) {
  BAGS_OR_SKIP();
  for (const char* compression : {"none", "bz2", "lz4"}) {
    std::string b = slurp(bag(std::string("clouds_") + compression + ".bag"));
    const FirstChunk chunk = firstChunk(b);
    if (std::string(compression) == "none") {
      putU32(b, chunk.data, 0x7FFFFFF0u);  // the first inner record's header length
    } else {
      for (std::size_t i = 0; i < 16; ++i) b[chunk.data + (std::string(compression) == "lz4" ? i : 40 + i)] ^= 0x5A;
    }
    const std::string what = openAndRead(writeCopy("corrupt.bag", b));
    EXPECT_NE(what.find("corrupt.bag: chunk at byte " + std::to_string(chunk.record)), std::string::npos)
        << compression << ": " << what;
  }
}

TEST(Ros1Bag, AbsurdLengthFields) {
  BAGS_OR_SKIP();
  const std::string full = slurp(bag("clouds_bz2.bag"));
  const FirstChunk chunk = firstChunk(full);
  std::string b = full;
  putU32(b, chunk.data_len_at, 0xFFFFFFF0u);
  std::string what = openAndRead(writeCopy("absurd.bag", b));
  EXPECT_NE(what.find("byte " + std::to_string(chunk.record)), std::string::npos) << what;
  EXPECT_NE(what.find("corrupt length"), std::string::npos) << what;
  b = full;
  putU32(b, chunk.record, 0xFFFFFFF0u);
  what = openAndRead(writeCopy("absurd.bag", b));
  EXPECT_NE(what.find("corrupt length"), std::string::npos) << what;
  // The chunk's declared uncompressed size.
  b = full;
  const std::size_t size_field = b.find("size=", chunk.record);
  ASSERT_LT(size_field, chunk.data);
  putU32(b, size_field + 5, 0xFFFFFFF0u);
  what = openAndRead(writeCopy("absurd.bag", b));
  EXPECT_NE(what.find("chunk"), std::string::npos) << what;
  // The bag header's index_pos pointing into the header.
  b = full;
  const std::size_t index_pos = b.find("index_pos=");
  b.replace(index_pos + 10, 8, std::string("\x05\0\0\0\0\0\0\0", 8));
  EXPECT_NE(openAndRead(writeCopy("absurd.bag", b)).find("index_pos"), std::string::npos);
}

}  // namespace
