// ROS 2 bags at the container level: SQLite3 (.db3, Humble and Jazzy schemas) and MCAP (zstd,
// lz4 and uncompressed chunks, with and without a summary, unchunked) written by
// write_ros2_bags.py, which CDR-serializes the same PointCloud2 and Imu messages independently of
// our code. Topics, types, definitions, counts, times and payload bytes must be what it wrote;
// corrupt or foreign files must be refused naming the file (and the row or byte).
#include <gtest/gtest.h>

#include <cstdlib>
#include <algorithm>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "io_error_expectations.hpp"
#include "mapstation/io/error.hpp"
#include "mapstation/recording/bag.hpp"
#include "mapstation/recording/messages.hpp"
#include "test_data.hpp"

namespace fs = std::filesystem;
using nlohmann::json;
using namespace mapstation;
using recording::BagFormat;

namespace {

std::string hexOf(const std::uint8_t* p, std::size_t n) {
  static const char* digits = "0123456789abcdef";
  std::string s;
  for (std::size_t i = 0; i < n; ++i) {
    s += digits[p[i] >> 4];
    s += digits[p[i] & 15];
  }
  return s;
}

int python(const std::string& args) { return std::system(("/usr/bin/python3 " + args).c_str()); }

class Ros2Bags : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(test::freshTempDir("ros2_bags"));
    ASSERT_EQ(python(std::string(MAPSTATION_ROS2_BAG_WRITER) + " " + dir_->string()), 0);
    expected_ = new json(json::parse(io::readWholeFile(*dir_ / "expected.json")));
  }
  static void TearDownTestSuite() {
    delete dir_;
    delete expected_;
  }
  static const fs::path& dir() { return *dir_; }
  static const json& expected() { return *expected_; }

  // Everything the reader gives, as (topic, log time, payload hex).
  static std::vector<std::tuple<std::string, std::int64_t, std::string>> readAll(recording::BagReader& bag,
                                                                                  const std::vector<std::string>& topics = {}) {
    std::vector<std::tuple<std::string, std::int64_t, std::string>> got;
    bag.readMessages(topics, [&](const recording::BagMessage& m) {
      got.emplace_back(m.topic->name, m.log_time_ns, hexOf(m.data, m.size));
      return true;
    });
    return got;
  }

  static void expectBagAsWritten(const fs::path& file, BagFormat format, bool has_definitions) {
    SCOPED_TRACE(file.string());
    const auto bag = recording::openBag(file);
    EXPECT_EQ(bag->format(), format);
    EXPECT_EQ(bag->file(), file);
    ASSERT_EQ(bag->topics().size(), 2u);
    for (const json& t : expected()["topics"]) {
      const auto it = std::find_if(bag->topics().begin(), bag->topics().end(), [&](const auto& b) { return b.name == t["name"]; });
      ASSERT_NE(it, bag->topics().end()) << t["name"];
      EXPECT_EQ(it->type, t["type"]);
      EXPECT_EQ(it->encoding, recording::MessageEncoding::Cdr);
      EXPECT_EQ(it->message_count, t["count"].get<std::uint64_t>());
      EXPECT_EQ(it->first_time_ns, t["first"].get<std::int64_t>());
      EXPECT_EQ(it->last_time_ns, t["last"].get<std::int64_t>());
      EXPECT_EQ(it->definition, has_definitions ? expected()["definitions"][it->type].get<std::string>() : "");
    }
    const auto got = readAll(*bag);
    const json& want = expected()["messages"];
    ASSERT_EQ(got.size(), want.size());
    for (std::size_t i = 0; i < got.size(); ++i) {
      EXPECT_EQ(std::get<0>(got[i]), want[i]["topic"]) << i;
      EXPECT_EQ(std::get<1>(got[i]), want[i]["log_time"].get<std::int64_t>()) << i;
      EXPECT_EQ(std::get<2>(got[i]), want[i]["data"]) << i;
    }
    // One topic only, and stopping early.
    const auto imu = readAll(*bag, {"/imu/data"});
    EXPECT_EQ(imu.size(), 25u);
    for (const auto& m : imu) EXPECT_EQ(std::get<0>(m), "/imu/data");
    EXPECT_TRUE(readAll(*bag, {"/not/there"}).empty());
    std::size_t seen = 0;
    bag->readMessages({}, [&](const recording::BagMessage&) { return ++seen < 3; });
    EXPECT_EQ(seen, 3u);
    EXPECT_NE(recording::describeBag(*bag).find("/livox/points  sensor_msgs/msg/PointCloud2  3 messages"), std::string::npos)
        << recording::describeBag(*bag);
  }

  static fs::path copyOf(const std::string& name, const std::string& as) {
    const fs::path to = test::freshTempDir("ros2_bags_" + as) / as;
    fs::copy_file(dir() / name, to);
    return to;
  }

 private:
  static fs::path* dir_;
  static json* expected_;
};
fs::path* Ros2Bags::dir_ = nullptr;
json* Ros2Bags::expected_ = nullptr;

TEST_F(Ros2Bags, SqliteHumble) { expectBagAsWritten(dir() / "humble.db3", BagFormat::Ros2Sqlite, false); }
TEST_F(Ros2Bags, SqliteJazzyWithMessageDefinitions) { expectBagAsWritten(dir() / "jazzy.db3", BagFormat::Ros2Sqlite, true); }
TEST_F(Ros2Bags, McapZstdChunksWithSummary) { expectBagAsWritten(dir() / "zstd.mcap", BagFormat::Ros2Mcap, true); }
TEST_F(Ros2Bags, McapLz4ChunksWithSummary) { expectBagAsWritten(dir() / "lz4.mcap", BagFormat::Ros2Mcap, true); }
TEST_F(Ros2Bags, McapWithoutSummaryIsScanned) { expectBagAsWritten(dir() / "plain.mcap", BagFormat::Ros2Mcap, true); }
TEST_F(Ros2Bags, McapUnchunked) { expectBagAsWritten(dir() / "unchunked.mcap", BagFormat::Ros2Mcap, true); }
TEST_F(Ros2Bags, McapUnchunkedWithSummaryIsScannedForTimes) {
  expectBagAsWritten(dir() / "unchunked_summary.mcap", BagFormat::Ros2Mcap, true);
}

TEST_F(Ros2Bags, BagFolderWithMetadataYaml) {
  const fs::path folder = test::freshTempDir("ros2_bag_folder") / "rosbag2_2024_01_01";
  fs::create_directories(folder);
  fs::copy_file(dir() / "jazzy.db3", folder / "rosbag2_2024_01_01_0.db3");
  std::ofstream(folder / "metadata.yaml") << "rosbag2_bagfile_information:\n  version: 9\n  storage_identifier: sqlite3\n"
                                             "  ros_distro: jazzy\n";
  EXPECT_TRUE(recording::looksLikeBag(folder));
  const auto bag = recording::openBag(folder);
  EXPECT_EQ(bag->file(), folder / "rosbag2_2024_01_01_0.db3");
  EXPECT_EQ(readAll(*bag).size(), 28u);
}

TEST_F(Ros2Bags, SqliteBagIsNeverModified) {
  const fs::path file = copyOf("humble.db3", "untouched.db3");
  const std::string before = io::readWholeFile(file);
  const auto mtime = fs::last_write_time(file);
  {
    const auto bag = recording::openBag(file);
    readAll(*bag);
  }
  EXPECT_EQ(io::readWholeFile(file), before);
  EXPECT_EQ(fs::last_write_time(file), mtime);
  for (const char* side : {"-journal", "-wal", "-shm"}) EXPECT_FALSE(fs::exists(file.string() + side)) << side;
}

TEST_F(Ros2Bags, SqliteWithoutRosbagTablesIsRefused) {
  const fs::path file = test::freshTempDir("ros2_foreign_db") / "notes.db3";
  ASSERT_EQ(python("-c \"import sqlite3,sys; d=sqlite3.connect(sys.argv[1]); d.execute('CREATE TABLE notes(x)'); d.commit()\" " +
                   file.string()), 0);
  test::expectIoErrorWhere([&] { recording::openBag(file); }, file, "not a rosbag2 bag", "", test::LocationMatch::Exact);
}

TEST_F(Ros2Bags, SqliteBadRowIsNamed) {
  const fs::path file = copyOf("humble.db3", "badrow.db3");
  ASSERT_EQ(python("-c \"import sqlite3,sys; d=sqlite3.connect(sys.argv[1]); d.execute(\\\"UPDATE messages SET data=3.5 WHERE id=7\\\"); "
                   "d.commit()\" " + file.string()), 0);
  const auto bag = recording::openBag(file);
  test::expectIoErrorWhere([&] { readAll(*bag); }, file, "not a blob", "row 7", test::LocationMatch::Exact);
}

// Found by fuzz_ros2_sqlite: stamps far apart overflowed the time span in describeBag.
TEST_F(Ros2Bags, SqliteExtremeTimestampsAreDescribed) {
  const fs::path file = copyOf("humble.db3", "extreme.db3");
  ASSERT_EQ(python("-c \"import sqlite3,sys; d=sqlite3.connect(sys.argv[1]); "
                   "d.execute('UPDATE messages SET timestamp=-9000000000000000000 WHERE id=1'); "
                   "d.execute('UPDATE messages SET timestamp=9000000000000000000 WHERE id=2'); d.commit()\" " + file.string()), 0);
  const auto bag = recording::openBag(file);
  EXPECT_EQ(bag->topics()[1].first_time_ns, -9000000000000000000);  // rows 1 and 2 are IMU samples
  EXPECT_EQ(bag->topics()[1].last_time_ns, 9000000000000000000);
  EXPECT_NE(recording::describeBag(*bag).find("time span: -9000000000.000 .. 9000000000.000 s (18000000000.000 s)"), std::string::npos)
      << recording::describeBag(*bag);
  EXPECT_EQ(readAll(*bag).size(), 28u);
}

TEST_F(Ros2Bags, TruncatedSqliteIsRefusedNamingTheFile) {
  const std::string bytes = io::readWholeFile(dir() / "humble.db3");
  for (std::size_t cut : {std::size_t{100}, std::size_t{1000}, std::size_t{4096}, bytes.size() / 2, bytes.size() - 4096}) {
    const fs::path file = test::freshTempDir("ros2_truncated_db") / ("cut" + std::to_string(cut) + ".db3");
    std::ofstream(file, std::ios::binary) << bytes.substr(0, cut);
    try {
      const auto bag = recording::openBag(file);
      readAll(*bag);
      ADD_FAILURE() << "a db3 cut at " << cut << " of " << bytes.size() << " bytes was read";
    } catch (const io::IoError& e) {
      EXPECT_EQ(e.file(), file.string()) << e.what();
    }
  }
}

TEST_F(Ros2Bags, CorruptMcapChunkIsRefusedWithItsOffset) {
  for (const char* name : {"zstd.mcap", "lz4.mcap", "plain.mcap"}) {
    SCOPED_TRACE(name);
    std::string bytes = io::readWholeFile(dir() / name);
    bytes[200] = static_cast<char>(bytes[200] ^ 0x10);  // inside the first chunk's records
    const fs::path file = test::freshTempDir("ros2_corrupt_mcap") / name;
    std::ofstream(file, std::ios::binary) << bytes;
    const bool summary = std::string(name) != "plain.mcap";
    if (summary) {
      // Opening reads the summary only (no chunk is decompressed), so it succeeds with the counts.
      const auto bag = recording::openBag(file);
      EXPECT_EQ(bag->topics().size(), 2u);
      EXPECT_EQ(bag->topics()[1].message_count, 25u);
      test::expectIoErrorWhere([&] { readAll(*bag); }, file, "Chunk record", "byte 51", test::LocationMatch::Exact);
    } else {
      // Without a summary, opening scans the chunks and finds it.
      test::expectIoErrorWhere([&] { recording::openBag(file); }, file, "Chunk record", "byte 51", test::LocationMatch::Exact);
    }
  }
}

// A recorder that was killed leaves an MCAP file without footer: it is read up to its last
// complete record, with a warning saying where it ends (the record-level reader refuses it).
TEST_F(Ros2Bags, CutOffMcapIsReadUpToItsLastCompleteRecord) {
  const json& want = expected()["messages"];
  for (const char* name : {"zstd.mcap", "plain.mcap", "unchunked.mcap"}) {
    const std::string bytes = io::readWholeFile(dir() / name);
    std::size_t previous = 0;
    for (std::size_t cut = 40; cut < bytes.size(); cut += 97) {
      SCOPED_TRACE(std::string(name) + " cut at " + std::to_string(cut));
      const fs::path file = test::freshTempDir("ros2_cut_mcap") / name;
      std::ofstream(file, std::ios::binary) << bytes.substr(0, cut);
      const auto bag = recording::openBag(file);
      ASSERT_FALSE(bag->warnings().empty());
      EXPECT_NE(bag->warnings()[0].find("cut off"), std::string::npos) << bag->warnings()[0];
      EXPECT_NE(recording::describeBag(*bag).find("warning: the file has no MCAP footer"), std::string::npos);
      std::uint64_t listed = 0;
      for (const auto& t : bag->topics()) listed += t.message_count;
      const auto got = readAll(*bag);
      ASSERT_EQ(got.size(), listed);
      ASSERT_LE(got.size(), want.size());
      for (std::size_t i = 0; i < got.size(); ++i) {
        EXPECT_EQ(std::get<1>(got[i]), want[i]["log_time"].get<std::int64_t>()) << i;
        EXPECT_EQ(std::get<2>(got[i]), want[i]["data"]) << i;
      }
      EXPECT_GE(got.size(), previous);
      previous = got.size();
    }
    EXPECT_GT(previous, 20u) << name;  // cut near the end: nearly everything read
    // Without the last byte of the closing magic: every message.
    const fs::path file = test::freshTempDir("ros2_cut_mcap") / name;
    std::ofstream(file, std::ios::binary) << bytes.substr(0, bytes.size() - 1);
    EXPECT_EQ(readAll(*recording::openBag(file)).size(), want.size()) << name;
  }
}

// End to end: MessageDecoder turns every bag's messages into the scans and IMU samples the script
// serialized (Humble's db3 has no definitions: the decoders' built-in ones are used).
class Ros2BagsDecoded : public Ros2Bags, public ::testing::WithParamInterface<const char*> {};

TEST_P(Ros2BagsDecoded, MessagesDecodeToWhatWasWritten) {
  const fs::path file = dir() / GetParam();
  const auto bag = recording::openBag(file);
  std::map<std::string, recording::MessageDecoder> decoders;
  for (const recording::BagTopic& t : bag->topics()) decoders.emplace(t.name, recording::MessageDecoder(t, bag->file()));
  std::size_t i = 0, scans = 0, imus = 0;
  const json& want = expected()["messages"];
  bag->readMessages({}, [&](const recording::BagMessage& m) {
    const json& c = want.at(i++)["content"];
    const recording::MessageDecoder& d = decoders.at(m.topic->name);
    const double stamp = c["stamp_ns"].get<std::int64_t>() * 1e-9;
    if (d.kind() == recording::MessageKind::PointCloud2) {
      const recording::LidarScan scan = d.decodeLidar(m);
      EXPECT_NEAR(scan.stamp, stamp, 1e-6);
      EXPECT_EQ(scan.frame_id, c["frame_id"]);
      const json& points = c["points"];
      EXPECT_EQ(scan.cloud.size(), points.size());
      EXPECT_TRUE(scan.cloud.isConsistent());
      EXPECT_EQ(scan.cloud.intensity.size(), points.size());
      EXPECT_EQ(scan.cloud.time.size(), points.size());
      EXPECT_EQ(scan.ring.size(), points.size());
      for (std::size_t k = 0; k < std::min(points.size(), scan.cloud.size()); ++k) {
        for (int axis = 0; axis < 3; ++axis) EXPECT_DOUBLE_EQ(scan.cloud.points[k][axis], points[k][axis].get<double>());
        if (k < scan.cloud.intensity.size()) {
          EXPECT_FLOAT_EQ(scan.cloud.intensity[k], points[k][3].get<float>());
        }
        if (k < scan.cloud.time.size()) {
          EXPECT_NEAR(scan.cloud.time[k], points[k][4].get<double>(), 1e-7);
        }
        if (k < scan.ring.size()) {
          EXPECT_EQ(scan.ring[k], points[k][5].get<int>());
        }
      }
      ++scans;
    } else {
      EXPECT_EQ(d.kind(), recording::MessageKind::Imu);
      const geometry::ImuSample s = d.decodeImu(m);
      EXPECT_NEAR(s.t, stamp, 1e-6);
      for (int axis = 0; axis < 3; ++axis) {
        EXPECT_DOUBLE_EQ(s.gyro[axis], c["gyro"][axis].get<double>());
        EXPECT_DOUBLE_EQ(s.acc[axis], c["acc"][axis].get<double>());
      }
      ++imus;
    }
    return true;
  });
  EXPECT_EQ(scans, 3u);
  EXPECT_EQ(imus, 25u);
}

INSTANTIATE_TEST_SUITE_P(AllStorages, Ros2BagsDecoded,
                         ::testing::Values("humble.db3", "jazzy.db3", "zstd.mcap", "lz4.mcap", "plain.mcap", "unchunked.mcap",
                                           "unchunked_summary.mcap"),
                         [](const auto& info) {
                           std::string name = info.param;
                           std::replace(name.begin(), name.end(), '.', '_');
                           return name;
                         });

}  // namespace
