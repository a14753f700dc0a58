// `mapstation new SESSION --bag FILE` end to end on ROS 1 bags written by python3-rosbag from a
// simulated garage drive (tests/session/write_drive_bag.py: PointCloud2 with per-point time on
// /points, sensor_msgs/Imu on /imu, a std_msgs/String on /status), then `--batch` on the result;
// the errors: a bad bag, an unknown topic, a topic of the wrong type, two LiDAR topics, a bad
// message half way; and the same drive as ROS 2 MCAP / SQLite3 bags (write_drive_ros2_bag.py).
//
// The ROS 1 tests skip without /usr/bin/python3 with rosbag (Debian python3-rosbag; a pyenv
// python3 on PATH has none), and fail instead when MAPSTATION_REQUIRE_SHARED=1 (CI).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>

#include "mapstation/io/imu_io.hpp"
#include "mapstation/io/point_cloud_io.hpp"
#include "mapstation/io/trajectory_io.hpp"
#include "mapstation/session/session.hpp"
#include "run_mapstation.hpp"
#include "test_data.hpp"

namespace mapstation::session {
namespace {

namespace fs = std::filesystem;
using test::CliRun;
using test::runMapstation;

constexpr double kEpoch = 1700000000.0;  // the bags' stamps are unix times, as a robot records them

const fs::path kScript = fs::path(MAPSTATION_TEST_SOURCE_DIR) / "write_drive_bag.py";
const fs::path kRos2Script = fs::path(MAPSTATION_TEST_SOURCE_DIR) / "write_drive_ros2_bag.py";

bool haveRosbag() {
  static const bool have = std::system("/usr/bin/python3 -c 'import rosbag' >/dev/null 2>&1") == 0;
  return have;
}

std::string quoted(const std::string& s) { return "'" + s + "'"; }

// Writes `session` as a bag with the script's `flags`; returns false (with the reason) on failure.
::testing::AssertionResult writeBag(const fs::path& session, const fs::path& bag, const std::string& flags = "") {
  const std::string command = "/usr/bin/python3 " + quoted(kScript.string()) + " " + quoted(session.string()) + " " +
                              quoted(bag.string()) + " " + flags;
  if (std::system(command.c_str()) != 0) return ::testing::AssertionFailure() << "failed: " << command;
  return ::testing::AssertionSuccess();
}

// A simulated drive, made once per test binary run: 12 s of the garage (2 s standing, then the
// first turns of the figure eight), Avia-like LiDAR, 200 Hz IMU.
const fs::path& simulatedDrive() {
  static const fs::path dir = [] {
    const fs::path d = test::freshTempDir("bag_session_drive");
    const CliRun sim = runMapstation({"simulate", "--out", (d / "garage").string(), "--scenario", "garage", "--sensor",
                                      "avia", "--duration", "12", "--seed", "3"});
    if (sim.exit_code != 0) ADD_FAILURE() << sim.err;
    return d / "garage";
  }();
  return dir;
}

#define SKIP_WITHOUT_ROSBAG()                                                                  \
  do {                                                                                         \
    if (!haveRosbag()) {                                                                       \
      if (::mapstation::test::sharedDataRequired()) {                                          \
        FAIL() << "/usr/bin/python3 has no rosbag (MAPSTATION_REQUIRE_SHARED=1 requires it)";    \
      }                                                                                        \
      GTEST_SKIP() << "/usr/bin/python3 has no rosbag (apt-get install python3-rosbag)";       \
    }                                                                                          \
  } while (0)

std::size_t lineCount(const std::string& s) { return static_cast<std::size_t>(std::count(s.begin(), s.end(), '\n')); }

TEST(NewFromBag, DriveBecomesASessionInStampOrderThenTheBatchRunsWithImu) {
  SKIP_WITHOUT_ROSBAG();
  const fs::path& sim = simulatedDrive();
  const Session truth = loadSession(sim);
  ASSERT_EQ(truth.scans.size(), 120u);
  const auto dir = test::freshTempDir("bag_session_drive_run");
  // Scans stored in swapped pairs: the session must come out in stamp order anyway.
  ASSERT_TRUE(writeBag(sim, dir / "drive.bag", "--swap-pairs --epoch " + std::to_string(kEpoch)));

  const CliRun info = runMapstation({"info", (dir / "drive.bag").string()});
  ASSERT_EQ(info.exit_code, 0) << info.err;
  EXPECT_NE(info.out.find("ROS 1 bag"), std::string::npos) << info.out;
  EXPECT_NE(info.out.find("/points"), std::string::npos) << info.out;
  EXPECT_NE(info.out.find("sensor_msgs/Imu"), std::string::npos) << info.out;

  const fs::path session_dir = dir / "from_bag";
  const CliRun made = runMapstation({"new", session_dir.string(), "--bag", (dir / "drive.bag").string()});
  ASSERT_EQ(made.exit_code, 0) << made.out << made.err;
  EXPECT_NE(made.out.find("scans: 120 from /points"), std::string::npos) << made.out;
  EXPECT_NE(made.out.find("per-point time: 120 of 120"), std::string::npos) << made.out;
  EXPECT_NE(made.out.find("out of stamp order, sorted"), std::string::npos) << made.out;
  EXPECT_NE(made.out.find("IMU: 2401 samples from /imu"), std::string::npos) << made.out;

  const Session s = loadSession(session_dir);
  ASSERT_EQ(s.scans.size(), truth.scans.size());
  EXPECT_EQ(s.imu_file, "imu.csv");
  for (std::size_t i = 0; i < s.scans.size(); ++i) {
    const Scan& scan = s.scans[i];
    EXPECT_EQ(scan.id, static_cast<ScanId>(i));
    EXPECT_EQ(scan.file, "scans/" + std::string(6 - std::to_string(i).size(), '0') + std::to_string(i) + ".pcd");
    // The sweep spans its points: begin = stamp + the earliest offset, end = stamp + the latest.
    EXPECT_NEAR(scan.t_begin, kEpoch + truth.scans[i].t_begin, 1e-3) << i;
    EXPECT_NEAR(scan.t_end, kEpoch + truth.scans[i].t_end, 2e-3) << i;
    EXPECT_LT(scan.t_begin, scan.t_end) << i;
    if (i > 0) {
      EXPECT_GT(scan.t_end, s.scans[i - 1].t_end) << i;
    }
  }
  // The scans are the simulator's (float32 in the bag), with time offsets from the first point.
  for (std::size_t i : {std::size_t(0), std::size_t(1), std::size_t(57)}) {
    const auto got = io::readPointCloud(s.resolve(s.scans[i].file));
    const auto want = io::readPointCloud(truth.resolve(truth.scans[i].file));
    ASSERT_EQ(got.size(), want.size()) << i;
    ASSERT_TRUE(got.hasTime() && got.hasIntensity()) << i;
    double first = INFINITY;
    for (double t : want.time) first = std::min(first, t);
    for (std::size_t k = 0; k < got.size(); k += 97) {
      EXPECT_LT((got.points[k] - want.points[k]).norm(), 1e-5) << i << "/" << k;
      EXPECT_EQ(got.intensity[k], want.intensity[k]);
      EXPECT_NEAR(got.time[k], want.time[k] - first, 1e-6) << i << "/" << k;
    }
  }
  const auto imu = io::readImu(session_dir / "imu.csv");
  const auto imu_truth = io::readImu(sim / "imu.csv");
  ASSERT_EQ(imu.size(), imu_truth.size());
  for (std::size_t k = 0; k < imu.size(); k += 50) {
    EXPECT_NEAR(imu[k].t, kEpoch + imu_truth[k].t, 1e-6);
    EXPECT_LT((imu[k].acc - imu_truth[k].acc).norm(), 1e-9);
    EXPECT_LT((imu[k].gyro - imu_truth[k].gyro).norm(), 1e-12);
  }

  // The batch pipeline on it: LiDAR-inertial odometry (the bag had an IMU), deskewing every scan.
  const CliRun batch = runMapstation(
      {"--batch", session_dir.string(), "--steps", "odometry,loops,posegraph", "--json", (dir / "report.json").string()});
  ASSERT_EQ(batch.exit_code, 0) << batch.out << batch.err;
  const auto report = nlohmann::json::parse(test::readFileText(dir / "report.json"));
  EXPECT_EQ(report["steps"][0]["figures"]["mode"], "lidar-inertial") << report.dump(2);
  EXPECT_GE(report["steps"][0]["figures"]["deskewed_scans"].get<int>(), 119) << report.dump(2);  // all but the first
  // Against the simulator's truth, poses relative to the first (the odometry starts at identity).
  const auto gt = io::readTrajectory(sim / "ground_truth" / "scan_poses.tum", io::TrajectoryFormat::Tum);
  const Session after = loadSession(session_dir);
  ASSERT_EQ(gt.size(), after.scans.size());
  double worst = 0.0;
  for (std::size_t i = 0; i < gt.size(); ++i) {
    ASSERT_TRUE(after.scans[i].odometry && after.scans[i].optimized) << i;
    const geometry::Pose3 want = gt.front().pose.inverse() * gt[i].pose;
    const geometry::Pose3 got = after.scans.front().odometry->inverse() * *after.scans[i].odometry;
    worst = std::max(worst, (want.translation() - got.translation()).norm());
  }
  EXPECT_LT(worst, 0.10) << "largest odometry position error over the 12 s drive";
}

TEST(NewFromBag, WithoutImuOrPerPointTime) {
  SKIP_WITHOUT_ROSBAG();
  const fs::path& sim = simulatedDrive();
  const auto dir = test::freshTempDir("bag_session_plain");
  ASSERT_TRUE(writeBag(sim, dir / "plain.bag", "--no-imu --time-field none --compression lz4"));
  const CliRun made = runMapstation({"new", (dir / "s").string(), "--bag", (dir / "plain.bag").string()});
  ASSERT_EQ(made.exit_code, 0) << made.out << made.err;
  EXPECT_NE(made.out.find("IMU: none"), std::string::npos) << made.out;
  EXPECT_NE(made.out.find("per-point time: 0 of 120"), std::string::npos) << made.out;
  const Session s = loadSession(dir / "s");
  EXPECT_TRUE(s.imu_file.empty());
  EXPECT_FALSE(fs::exists(dir / "s" / "imu.csv"));
  const Session truth = loadSession(sim);
  for (std::size_t i = 0; i < s.scans.size(); ++i) {
    EXPECT_EQ(s.scans[i].t_begin, s.scans[i].t_end);  // one time: the stamp
    EXPECT_NEAR(s.scans[i].t_begin, kEpoch + truth.scans[i].t_begin, 1e-6);
  }
  EXPECT_FALSE(io::readPointCloud(s.resolve(s.scans[0].file)).hasTime());

  // Ouster-style uint32 nanosecond offsets, bz2 chunks: the same times as the float seconds.
  ASSERT_TRUE(writeBag(sim, dir / "ns.bag", "--time-field t --compression bz2"));
  const CliRun ns = runMapstation({"new", (dir / "ns").string(), "--bag", (dir / "ns.bag").string()});
  ASSERT_EQ(ns.exit_code, 0) << ns.out << ns.err;
  const Session n = loadSession(dir / "ns");
  for (std::size_t i = 0; i < n.scans.size(); ++i) EXPECT_NEAR(n.scans[i].t_end, kEpoch + truth.scans[i].t_end, 2e-3);
}

TEST(NewFromBag, TopicChoiceAndItsErrors) {
  SKIP_WITHOUT_ROSBAG();
  const fs::path& sim = simulatedDrive();
  const auto dir = test::freshTempDir("bag_session_topics");
  const fs::path bag = dir / "two_lidars.bag";
  ASSERT_TRUE(writeBag(sim, bag, "--second-lidar"));
  const auto expectError = [&](const std::vector<std::string>& extra, const std::vector<std::string>& phrases,
                               const std::string& name) {
    std::vector<std::string> args = {"new", (dir / name).string(), "--bag", bag.string()};
    args.insert(args.end(), extra.begin(), extra.end());
    const CliRun run = runMapstation(args);
    EXPECT_EQ(run.exit_code, 1) << run.out << run.err;
    EXPECT_EQ(lineCount(run.err), 1u) << run.err;
    EXPECT_NE(run.err.find(bag.string()), std::string::npos) << run.err;
    for (const auto& p : phrases) EXPECT_NE(run.err.find(p), std::string::npos) << "'" << p << "' in " << run.err;
    EXPECT_FALSE(fs::exists(dir / name)) << "nothing is written when the topics do not fit";
    return true;
  };
  // Two LiDAR topics: the candidates with type and count, and the flag that chooses.
  expectError({}, {"2 LiDAR topics", "/points (sensor_msgs/PointCloud2, 120 messages)",
                   "/points_rear (sensor_msgs/PointCloud2, 3 messages)", "--lidar-topic"},
              "ambiguous");
  expectError({"--lidar-topic", "/nothing"}, {"no topic '/nothing'", "/status (std_msgs/String, 1 messages)"}, "unknown");
  expectError({"--lidar-topic", "/status"}, {"topic '/status' (std_msgs/String) is not a LiDAR topic"}, "not_lidar");
  expectError({"--lidar-topic", "/imu"}, {"(sensor_msgs/Imu) is not a LiDAR topic"}, "imu_as_lidar");
  expectError({"--lidar-topic", "/points", "--imu-topic", "/points_rear"}, {"is not an IMU topic"}, "lidar_as_imu");

  const CliRun chosen = runMapstation({"new", (dir / "rear").string(), "--bag", bag.string(), "--lidar-topic",
                                       "/points_rear", "--imu-topic", "/imu"});
  ASSERT_EQ(chosen.exit_code, 0) << chosen.err;
  EXPECT_EQ(loadSession(dir / "rear").scans.size(), 3u);
}

TEST(NewFromBag, BadRecordingsAndForce) {
  SKIP_WITHOUT_ROSBAG();
  const fs::path& sim = simulatedDrive();
  const auto dir = test::freshTempDir("bag_session_bad");
  ASSERT_TRUE(writeBag(sim, dir / "good.bag", "--no-imu"));

  // Not a recording at all, a missing file: one line naming the file, nothing written.
  std::ofstream(dir / "text.bag") << "this is not a bag\n";
  for (const fs::path& bad : {dir / "text.bag", dir / "missing.bag"}) {
    const CliRun run = runMapstation({"new", (dir / "s_bad").string(), "--bag", bad.string()});
    EXPECT_EQ(run.exit_code, 1) << run.err;
    EXPECT_NE(run.err.find(bad.string()), std::string::npos) << run.err;
    EXPECT_EQ(lineCount(run.err), 1u) << run.err;
    EXPECT_FALSE(fs::exists(dir / "s_bad"));
  }

  // A message that does not hold what it says, half way: fails naming the file and the topic;
  // neither a session nor its scans are left, not even the folder.
  ASSERT_TRUE(writeBag(sim, dir / "bad_message.bag", "--no-imu --bad-message 60"));
  const CliRun bad = runMapstation({"new", (dir / "s_bad_message").string(), "--bag", (dir / "bad_message.bag").string()});
  EXPECT_EQ(bad.exit_code, 1) << bad.out << bad.err;
  EXPECT_NE(bad.err.find("bad_message.bag"), std::string::npos) << bad.err;
  EXPECT_NE(bad.err.find("/points"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(dir / "s_bad_message")) << "the folder made for the session is removed again";
  // The same into an existing folder: the folder stays, nothing of ours is left in it.
  fs::create_directories(dir / "existing");
  EXPECT_EQ(runMapstation({"new", (dir / "existing").string(), "--bag", (dir / "bad_message.bag").string()}).exit_code, 1);
  EXPECT_TRUE(fs::is_empty(dir / "existing"));

  // Cut off in the middle (a recorder that died): the messages before the cut, with a warning.
  {
    const std::string bytes = test::readFileText(dir / "good.bag");
    std::ofstream(dir / "cut.bag", std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size() / 2));
  }
  const CliRun cut = runMapstation({"new", (dir / "s_cut").string(), "--bag", (dir / "cut.bag").string()});
  ASSERT_EQ(cut.exit_code, 0) << cut.out << cut.err;
  EXPECT_NE(cut.err.find("mapstation new: warning: " + (dir / "cut.bag").string()), std::string::npos) << cut.err;
  EXPECT_NE(cut.err.find("cut off"), std::string::npos) << cut.err;
  const std::size_t kept = loadSession(dir / "s_cut").scans.size();
  EXPECT_GT(kept, 40u);
  EXPECT_LT(kept, 80u);

  // --force as `new` has it: refused without, the old session.json kept as .bak with it.
  const fs::path s = dir / "s";
  ASSERT_EQ(runMapstation({"new", s.string(), "--bag", (dir / "good.bag").string()}).exit_code, 0);
  const CliRun again = runMapstation({"new", s.string(), "--bag", (dir / "good.bag").string()});
  EXPECT_EQ(again.exit_code, 1);
  EXPECT_NE(again.err.find("--force"), std::string::npos) << again.err;
  const CliRun forced = runMapstation({"new", s.string(), "--bag", (dir / "good.bag").string(), "--force"});
  ASSERT_EQ(forced.exit_code, 0) << forced.err;
  EXPECT_NE(forced.out.find("replaced"), std::string::npos) << forced.out;
  EXPECT_TRUE(fs::exists(s / "session.json.bak"));
  EXPECT_EQ(loadSession(s).scans.size(), 120u);

  // A scans/ folder that `new --bag` did not write is never replaced, not even with --force.
  const fs::path own = dir / "own";
  fs::create_directories(own / "scans");
  std::ofstream(own / "scans" / "mine.pcd") << "my own scan";
  ASSERT_EQ(runMapstation({"new", own.string(), "--scans", (own / "scans").string()}).exit_code, 0);
  const CliRun refused = runMapstation({"new", own.string(), "--bag", (dir / "good.bag").string(), "--force"});
  EXPECT_EQ(refused.exit_code, 1);
  EXPECT_NE(refused.err.find("was not written by `new --bag`"), std::string::npos) << refused.err;
  EXPECT_EQ(test::readFileText(own / "scans" / "mine.pcd"), "my own scan");

  // Usage errors: exit 2 before anything is read.
  EXPECT_EQ(runMapstation({"new", s.string(), "--bag", (dir / "good.bag").string(), "--imu", "x.csv"}).exit_code, 2);
  EXPECT_EQ(runMapstation({"new", s.string(), "--bag", (dir / "good.bag").string(), "--scans", "x"}).exit_code, 2);
  EXPECT_EQ(runMapstation({"new", s.string(), "--scans", "x", "--lidar-topic", "/points"}).exit_code, 2);
}

// A repeated stamp, a NaN IMU sample, --no-imu; imu.csv and scans.partial that are not ours.
TEST(NewFromBag, RepeatedStampsNanImuAndFilesNotOurs) {
  SKIP_WITHOUT_ROSBAG();
  const fs::path& sim = simulatedDrive();
  const auto dir = test::freshTempDir("bag_session_repeat");
  ASSERT_TRUE(writeBag(sim, dir / "odd.bag", "--repeat-stamp 30 --nan-imu 100"));

  // The scan repeating the stamp before is left out (times strictly increasing); the NaN sample too.
  const CliRun made = runMapstation({"new", (dir / "s").string(), "--bag", (dir / "odd.bag").string()});
  ASSERT_EQ(made.exit_code, 0) << made.out << made.err;
  EXPECT_NE(made.out.find("warning: 1 scans left out"), std::string::npos) << made.out;
  EXPECT_NE(made.out.find("warning: 1 IMU samples with NaN/Inf values left out"), std::string::npos) << made.out;
  const Session s = loadSession(dir / "s");
  ASSERT_EQ(s.scans.size(), 119u);
  for (std::size_t i = 1; i < s.scans.size(); ++i) EXPECT_LT(s.scans[i - 1].t_end, s.scans[i].t_end) << i;
  const auto imu = io::readImu(dir / "s" / "imu.csv");
  EXPECT_EQ(imu.size() + 1, io::readImu(sim / loadSession(sim).imu_file).size());
  EXPECT_FALSE(fs::exists(dir / "s" / "imu.csv.partial"));
  EXPECT_FALSE(fs::exists(dir / "s" / "imu.csv.old"));

  // --force replaces our imu.csv; --no-imu leaves the IMU out.
  const CliRun forced = runMapstation({"new", (dir / "s").string(), "--bag", (dir / "odd.bag").string(), "--force"});
  ASSERT_EQ(forced.exit_code, 0) << forced.out << forced.err;
  EXPECT_NE(forced.out.find("session.json.bak"), std::string::npos) << forced.out;
  EXPECT_FALSE(fs::exists(dir / "s" / "imu.csv.old"));
  const CliRun no_imu = runMapstation({"new", (dir / "n").string(), "--bag", (dir / "odd.bag").string(), "--no-imu"});
  ASSERT_EQ(no_imu.exit_code, 0) << no_imu.out << no_imu.err;
  EXPECT_NE(no_imu.out.find("IMU: none"), std::string::npos) << no_imu.out;
  EXPECT_TRUE(loadSession(dir / "n").imu_file.empty());
  EXPECT_FALSE(fs::exists(dir / "n" / "imu.csv"));

  // Someone's imu.csv in a folder without a session: refused, untouched, nothing written.
  fs::create_directories(dir / "mine");
  std::ofstream(dir / "mine" / "imu.csv") << "my imu";
  for (const bool force : {false, true}) {
    std::vector<std::string> args = {"new", (dir / "mine").string(), "--bag", (dir / "odd.bag").string()};
    if (force) args.push_back("--force");
    const CliRun refused = runMapstation(args);
    EXPECT_EQ(refused.exit_code, 1) << refused.out;
    EXPECT_NE(refused.err.find("imu.csv"), std::string::npos) << refused.err;
    EXPECT_EQ(test::readFileText(dir / "mine" / "imu.csv"), "my imu");
    EXPECT_FALSE(fs::exists(dir / "mine" / "session.json"));
    EXPECT_FALSE(fs::exists(dir / "mine" / "scans"));
  }

  // A scans.partial that is not ours is never removed.
  fs::create_directories(dir / "p" / "scans.partial");
  std::ofstream(dir / "p" / "scans.partial" / "keep.txt") << "keep";
  const CliRun partial = runMapstation({"new", (dir / "p").string(), "--bag", (dir / "odd.bag").string()});
  EXPECT_EQ(partial.exit_code, 1) << partial.out;
  EXPECT_NE(partial.err.find("scans.partial"), std::string::npos) << partial.err;
  EXPECT_EQ(test::readFileText(dir / "p" / "scans.partial" / "keep.txt"), "keep");
}

// Other drivers' layouts, from tests/recording/write_ros1_bags.py : Ouster
// (uint32 ns `t`), x y z only, Velodyne (float `time`, ring), Livox CustomMsg (offset_time).
TEST(NewFromBag, EveryLidarLayoutOfTheRecordingTests) {
  SKIP_WITHOUT_ROSBAG();
  const auto dir = test::freshTempDir("bag_session_layouts");
  const fs::path writer = fs::path(MAPSTATION_TEST_SOURCE_DIR) / ".." / "recording" / "write_ros1_bags.py";
  ASSERT_EQ(std::system(("/usr/bin/python3 " + quoted(writer.string()) + " " + quoted(dir.string()) + " >/dev/null").c_str()), 0);
  const fs::path bag = dir / "clouds_lz4.bag";
  for (const auto& [topic, timed] : std::vector<std::pair<std::string, bool>>{
           {"/os/points", true}, {"/points_xyz", false}, {"/velodyne_points", true}, {"/livox/lidar", true}}) {
    SCOPED_TRACE(topic);
    std::string folder = "s" + topic;
    std::replace(folder.begin(), folder.end(), '/', '_');
    const CliRun run = runMapstation({"new", (dir / folder).string(), "--bag", bag.string(), "--lidar-topic", topic});
    ASSERT_EQ(run.exit_code, 0) << run.err;
    const Session s = loadSession(dir / folder);
    ASSERT_EQ(s.scans.size(), 6u);
    EXPECT_EQ(s.imu_file, "imu.csv");
    for (const Scan& scan : s.scans) {
      EXPECT_EQ(scan.t_begin < scan.t_end, timed) << scan.id;
      EXPECT_EQ(io::readPointCloud(s.resolve(scan.file)).hasTime(), timed) << scan.id;
    }
  }
}

// ROS 2: the same drive as MCAP (zstd chunks), as a Jazzy SQLite3 file and as a Humble bag
// folder (NAME_0.db3 + metadata.yaml), written by tests/recording/write_ros2_bags.py's writers.
TEST(NewFromBag, Ros2BagsInEveryStorage) {
  const fs::path& sim = simulatedDrive();
  const Session truth = loadSession(sim);
  const auto dir = test::freshTempDir("bag_session_ros2");
  for (const std::string name : {"drive.mcap", "drive.db3", "drive_folder"}) {
    SCOPED_TRACE(name);
    const std::string command = "/usr/bin/python3 " + quoted(kRos2Script.string()) + " " + quoted(sim.string()) + " " +
                                quoted((dir / name).string());
    ASSERT_EQ(std::system(command.c_str()), 0) << command;
    std::string folder = "session_" + name;
    std::replace(folder.begin(), folder.end(), '.', '_');  // session_drive_mcap, ...
    const fs::path session_dir = dir / folder;
    const CliRun made = runMapstation({"new", session_dir.string(), "--bag", (dir / name).string()});
    ASSERT_EQ(made.exit_code, 0) << made.out << made.err;
    EXPECT_NE(made.out.find(name == "drive.mcap" ? "ROS 2 bag (MCAP)" : "ROS 2 bag (SQLite3)"), std::string::npos)
        << made.out;
    EXPECT_NE(made.out.find("scans: 120 from /livox/points (sensor_msgs/msg/PointCloud2)"), std::string::npos) << made.out;
    EXPECT_NE(made.out.find("IMU: 2401 samples from /imu/data"), std::string::npos) << made.out;
    const Session s = loadSession(session_dir);
    ASSERT_EQ(s.scans.size(), truth.scans.size());
    for (std::size_t i = 0; i < s.scans.size(); ++i) {
      EXPECT_NEAR(s.scans[i].t_begin, kEpoch + truth.scans[i].t_begin, 1e-3) << i;
      EXPECT_NEAR(s.scans[i].t_end, kEpoch + truth.scans[i].t_end, 2e-3) << i;
    }
    const CliRun info = runMapstation({"info", (dir / name).string()});
    EXPECT_EQ(info.exit_code, 0) << info.err;
    EXPECT_NE(info.out.find("/imu/data  sensor_msgs/msg/Imu  2401 messages"), std::string::npos) << info.out;
  }
  // The MCAP one through LiDAR-inertial odometry.
  const CliRun batch = runMapstation({"--batch", (dir / "session_drive_mcap").string(), "--steps", "odometry", "--json",
                                      (dir / "report.json").string()});
  ASSERT_EQ(batch.exit_code, 0) << batch.out << batch.err;
  const auto report = nlohmann::json::parse(test::readFileText(dir / "report.json"));
  EXPECT_EQ(report["steps"][0]["figures"]["mode"], "lidar-inertial") << report.dump(2);
}

}  // namespace
}  // namespace mapstation::session
