// Whole simulated sessions: loadable through the session and io readers for every sensor,
// bit-identical for a seed whatever the thread count, and free of ground truth in session.json.
#include <gtest/gtest.h>

#include <atomic>
#include <fstream>
#include <iterator>
#include <map>
#include <nlohmann/json.hpp>

#include "mapstation/io/error.hpp"
#include "mapstation/io/imu_io.hpp"
#include "mapstation/io/point_cloud_io.hpp"
#include "mapstation/io/trajectory_io.hpp"
#include "mapstation/session/session.hpp"
#include "mapstation/simulation/session_simulator.hpp"
#include "test_data.hpp"

namespace fs = std::filesystem;
namespace ms = mapstation::simulation;
namespace io = mapstation::io;

namespace {

std::string roomScenario() { return mapstation::test::testDataFile("simulation/room_scenario.json").string(); }

std::string fileBytes(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Every regular file under `dir`, by relative path, with its content.
std::map<std::string, std::string> folderContents(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    if (entry.is_regular_file()) files[fs::relative(entry.path(), dir).string()] = fileBytes(entry.path());
  }
  return files;
}

void collectNumbersAndKeys(const nlohmann::json& j, std::vector<double>& numbers, std::vector<std::string>& keys,
                           std::vector<std::string>& strings) {
  if (j.is_number()) numbers.push_back(j.get<double>());
  if (j.is_string()) strings.push_back(j.get<std::string>());
  if (j.is_object()) {
    for (const auto& item : j.items()) {
      keys.push_back(item.key());
      collectNumbersAndKeys(item.value(), numbers, keys, strings);
    }
  }
  if (j.is_array()) {
    for (const auto& v : j) collectNumbersAndKeys(v, numbers, keys, strings);
  }
}

}  // namespace

class SimulatedGarageSession : public ::testing::TestWithParam<ms::LidarModel> {};

TEST_P(SimulatedGarageSession, ThreeSecondsWriteALoadableSession) {
  const ms::LidarModel model = GetParam();
  ms::SimulationOptions options;
  options.output_dir = mapstation::test::freshTempDir(std::string("sim_garage_") + ms::lidarModelName(model));
  options.scenario = "garage";
  options.duration = 3.0;
  options.sensor = model;
  const ms::SimulationResult result = ms::simulateSession(options);
  EXPECT_EQ(result.scans, 30u);
  EXPECT_EQ(result.imu_samples, 601u);
  EXPECT_GT(result.points, result.rays * 9 / 10);  // a closed garage: nearly every ray returns
  EXPECT_NE(result.summary().find("30 scans"), std::string::npos) << result.summary();

  const auto session = mapstation::session::loadSession(options.output_dir);
  ASSERT_EQ(session.scans.size(), 30u);
  EXPECT_EQ(session.imu_file, "imu.csv");
  EXPECT_EQ(session.settings.at("lidar").at("model"), ms::lidarModelName(model));
  EXPECT_EQ(session.settings.at("simulation").at("scenario"), "garage");
  EXPECT_EQ(session.settings.at("simulation").at("seed"), 1);
  EXPECT_TRUE(session.settings.at("extrinsic").contains("translation"));
  const ms::LidarSpec spec = ms::lidarSpec(model);
  for (std::size_t i = 0; i < session.scans.size(); ++i) {
    const auto& scan = session.scans[i];
    EXPECT_DOUBLE_EQ(scan.t_begin, 0.1 * static_cast<double>(i));
    EXPECT_DOUBLE_EQ(scan.t_end, 0.1 * static_cast<double>(i + 1));
    EXPECT_EQ(scan.sensor_id, ms::lidarModelName(model));
    EXPECT_FALSE(scan.bestPose().has_value());
  }
  for (std::size_t i : {std::size_t{0}, std::size_t{29}}) {
    io::ReadReport report;
    const auto cloud = io::readPointCloud(session.resolve(session.scans[i].file), &report);
    EXPECT_EQ(report.dropped_non_finite, 0u);
    ASSERT_TRUE(cloud.hasTime() && cloud.hasIntensity());
    EXPECT_GT(cloud.size(), spec.raysPerFrame() * 9 / 10);
    EXPECT_GE(*std::min_element(cloud.time.begin(), cloud.time.end()), 0.0);
    EXPECT_LT(*std::max_element(cloud.time.begin(), cloud.time.end()), 0.1);
    for (const auto& p : cloud.points) ASSERT_LE(p.norm(), spec.max_range + 0.2);
  }
  const auto imu = io::readImu(session.resolve(session.imu_file));
  ASSERT_EQ(imu.size(), 601u);
  EXPECT_NEAR(imu.front().acc.norm(), 9.80665, 0.2);  // standing still: gravity (+ bias, noise)
  EXPECT_NEAR(imu.back().t, 3.0, 1e-9);
  const auto truth = io::readTrajectory(options.output_dir / "ground_truth" / "trajectory.tum");
  ASSERT_EQ(truth.size(), 601u);
  const auto scan_truth = io::readTrajectory(options.output_dir / "ground_truth" / "scan_poses.tum");
  ASSERT_EQ(scan_truth.size(), 30u);
  EXPECT_NEAR(scan_truth.back().t, 3.0, 1e-9);  // at the scan END
  EXPECT_TRUE(fs::exists(options.output_dir / "ground_truth" / "README.txt"));
}

INSTANTIATE_TEST_SUITE_P(Sensors, SimulatedGarageSession,
                         ::testing::Values(ms::LidarModel::Avia, ms::LidarModel::Mid360, ms::LidarModel::Spinning32),
                         [](const auto& info) { return std::string(ms::lidarModelName(info.param)); });

TEST(SimulatedSession, SameSeedGivesIdenticalFilesOnOneOrTwoThreads) {
  ms::SimulationOptions options;
  options.scenario = roomScenario();
  options.duration = 1.5;
  options.output_dir = mapstation::test::freshTempDir("sim_determinism_1");
  options.threads = 1;
  ms::simulateSession(options);
  const auto one = folderContents(options.output_dir);
  options.output_dir = mapstation::test::freshTempDir("sim_determinism_2");
  options.threads = 2;
  const auto result = ms::simulateSession(options);
  EXPECT_EQ(result.threads_used, 2);
  const auto two = folderContents(options.output_dir);
  ASSERT_EQ(one.size(), two.size());
  EXPECT_GE(one.size(), 15u + 5u);  // 15 scans, imu, session, 3 ground-truth files
  for (const auto& [name, bytes] : one) {
    ASSERT_TRUE(two.count(name)) << name;
    EXPECT_TRUE(bytes == two.at(name)) << name << " differs between 1 and 2 threads";
  }
  // Another seed changes the noise, hence the scans and the IMU, but not the ground truth.
  options.output_dir = mapstation::test::freshTempDir("sim_determinism_3");
  options.seed = 2;
  ms::simulateSession(options);
  const auto other = folderContents(options.output_dir);
  EXPECT_FALSE(other.at("scans/scan_000003.pcd") == one.at("scans/scan_000003.pcd"));
  EXPECT_FALSE(other.at("imu.csv") == one.at("imu.csv"));
  EXPECT_TRUE(other.at("ground_truth/scan_poses.tum") == one.at("ground_truth/scan_poses.tum"));
}

TEST(SimulatedSession, SessionJsonHoldsNoGroundTruth) {
  ms::SimulationOptions options;
  options.scenario = roomScenario();
  options.duration = 1.0;
  options.output_dir = mapstation::test::freshTempDir("sim_no_truth");
  ms::simulateSession(options);
  const auto json = nlohmann::json::parse(fileBytes(options.output_dir / "session.json"));
  std::vector<double> numbers;
  std::vector<std::string> keys, strings;
  collectNumbersAndKeys(json, numbers, keys, strings);
  // No pose set is filled in, and nothing points at the ground-truth folder.
  for (const auto& scan : json.at("scans")) {
    for (const char* pose : {"initial", "odometry", "optimized", "refined"}) {
      EXPECT_TRUE(!scan.contains(pose) || scan.at(pose).is_null()) << pose;
    }
  }
  EXPECT_TRUE(!json.contains("edges") || json.at("edges").empty());
  EXPECT_TRUE(!json.contains("loop_closures") || json.at("loop_closures").empty());
  for (const auto& key : keys) {
    EXPECT_EQ(key.find("ground"), std::string::npos) << key;
    EXPECT_EQ(key.find("trajectory"), std::string::npos) << key;
  }
  for (const auto& s : strings) EXPECT_EQ(s.find("ground_truth"), std::string::npos) << s;
  // No ground-truth coordinate appears anywhere in the file.
  const auto truth = io::readTrajectory(options.output_dir / "ground_truth" / "trajectory.tum");
  for (const auto& stamped : truth) {
    for (int k = 0; k < 3; ++k) {
      const double c = stamped.pose.translation()[k];
      for (double n : numbers) ASSERT_NE(n, c) << "ground-truth coordinate " << c << " in session.json";
    }
  }
}

TEST(SimulatedSession, LasScansCarryAbsoluteTimes) {
  ms::SimulationOptions options;
  options.scenario = roomScenario();
  options.duration = 0.5;
  options.format = ms::ScanFileFormat::Las;
  options.output_dir = mapstation::test::freshTempDir("sim_las");
  ms::simulateSession(options);
  const auto session = mapstation::session::loadSession(options.output_dir);
  ASSERT_EQ(session.scans.size(), 5u);
  EXPECT_EQ(fs::path(session.scans[3].file).extension(), ".las");
  const auto cloud = io::readPointCloud(session.resolve(session.scans[3].file));
  ASSERT_TRUE(cloud.hasTime());
  EXPECT_GE(*std::min_element(cloud.time.begin(), cloud.time.end()), 0.3 - 1e-6);
  EXPECT_LT(*std::max_element(cloud.time.begin(), cloud.time.end()), 0.4);
  EXPECT_EQ(session.settings.at("lidar").at("point_time"), "absolute");
}

TEST(SimulatedSession, NoImuAndOverwriteRules) {
  ms::SimulationOptions options;
  options.scenario = roomScenario();
  options.duration = 1.0;
  options.write_imu = false;
  options.output_dir = mapstation::test::freshTempDir("sim_overwrite");
  ms::simulateSession(options);
  EXPECT_FALSE(fs::exists(options.output_dir / "imu.csv"));
  EXPECT_EQ(mapstation::session::loadSession(options.output_dir).imu_file, "");
  EXPECT_TRUE(fs::exists(options.output_dir / "ground_truth" / "trajectory.tum"));
  // A second run into the same folder is refused unless asked to overwrite...
  EXPECT_THROW(ms::simulateSession(options), io::IoError);
  // ...and then replaces the session, leaving no stale scan of the longer run behind.
  options.overwrite = true;
  options.duration = 0.5;
  ms::simulateSession(options);
  EXPECT_EQ(mapstation::session::loadSession(options.output_dir).scans.size(), 5u);
  std::size_t scan_files = 0;
  for (const auto& entry : fs::directory_iterator(options.output_dir / "scans")) scan_files += entry.is_regular_file();
  EXPECT_EQ(scan_files, 5u);
}

TEST(SimulatedSession, RefusesAScenarioWhosePathHitsAnObstacle) {
  ms::SimulationOptions options;
  options.scenario = mapstation::test::testDataFile("simulation/collision_scenario.json").string();
  options.duration = 1.0;
  options.output_dir = mapstation::test::freshTempDir("sim_collision");
  try {
    ms::simulateSession(options);
    FAIL() << "no error";
  } catch (const io::IoError& e) {
    EXPECT_NE(std::string(e.what()).find("trajectory comes within"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("pillar"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(options.output_dir / "session.json"));
  options.duration = -1.0;
  EXPECT_THROW(ms::simulateSession(options), std::invalid_argument);
}

// The simulator reports through core/common's Progress: one report per scan, ending at 1, and a
// cancel stops it before session.json is written.
struct CountingProgress : mapstation::common::Progress {
  void report(double fraction, const std::string& text) override {
    fractions.push_back(fraction);
    last_text = text;
    if (cancel_after > 0 && fractions.size() >= cancel_after) stop = true;
  }
  bool cancelled() const override { return stop; }
  std::vector<double> fractions;
  std::string last_text;
  std::size_t cancel_after = 0;
  std::atomic<bool> stop{false};
};

TEST(SimulatedSession, ReportsEachScanAndCanBeCancelled) {
  ms::SimulationOptions options;
  options.scenario = "garage";
  options.duration = 1.0;
  options.output_dir = mapstation::test::freshTempDir("sim_progress");
  CountingProgress progress;
  const ms::SimulationResult result = ms::simulateSession(options, &progress);
  ASSERT_EQ(progress.fractions.size(), result.scans);
  EXPECT_EQ(progress.fractions.back(), 1.0);
  EXPECT_EQ(progress.last_text, "scan 10/10");

  options.duration = 3.0;
  options.output_dir = mapstation::test::freshTempDir("sim_cancelled");
  CountingProgress cancelling;
  cancelling.cancel_after = 3;
  EXPECT_THROW(ms::simulateSession(options, &cancelling), mapstation::common::Cancelled);
  EXPECT_LT(cancelling.fractions.size(), 30u);
  EXPECT_FALSE(fs::exists(options.output_dir / "session.json"));
}
