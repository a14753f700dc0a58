// An HDMapping session with its LAZ scans, end to end: a short simulated garage drive written the
// way HDMapping's LIO leaves a session (scan_lio_K.laz by our LAZ writer, a RESSO poses.reg, a
// .mjs naming them with foreign Windows paths), then `mapstation new --hdmapping`, the whole
// `--batch` pipeline, and `export --map` to .laz.
#include <gtest/gtest.h>

#include <fstream>
#include <iomanip>
#include <nlohmann/json.hpp>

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

void writeReg(const fs::path& file, const std::vector<std::string>& names, const std::vector<geometry::Pose3>& poses) {
  std::ofstream out(file);
  out << std::setprecision(17) << names.size() << "\n";
  for (std::size_t i = 0; i < names.size(); ++i) {
    out << names[i] << "\n";
    const Eigen::Matrix4d m = poses[i].matrix();
    for (int r = 0; r < 4; ++r) out << m(r, 0) << " " << m(r, 1) << " " << m(r, 2) << " " << m(r, 3) << "\n";
  }
}

TEST(HdmappingLazSession, ImportsAndRunsTheWholeBatchPipeline) {
  const auto dir = test::freshTempDir("hdmapping_laz_session");
  const CliRun sim = runMapstation({"simulate", "--out", (dir / "sim").string(), "--scenario", "garage", "--duration",
                                    "6", "--seed", "3", "--no-imu"});
  ASSERT_EQ(sim.exit_code, 0) << sim.err;
  const Session drive = loadSession(dir / "sim");
  const auto truth = io::readTrajectory(dir / "sim" / "ground_truth" / "scan_poses.tum", io::TrajectoryFormat::Tum);
  ASSERT_EQ(truth.size(), drive.scans.size());

  // Every 5th scan as a keyframe: scan_lio_K.laz (LAS 1.2 point format 1: GPS time kept), with
  // its true pose a few centimetres off as the session's poses.
  const fs::path hd = dir / "hdmapping_run";
  fs::create_directories(hd);
  std::vector<std::string> names;
  std::vector<geometry::Pose3> poses, true_poses;
  nlohmann::json laz_files = nlohmann::json::array();
  for (std::size_t i = 0, k = 0; i < drive.scans.size(); i += 5, ++k) {
    const std::string name = "scan_lio_" + std::to_string(k) + ".laz";
    io::writePointCloud(hd / name, io::readPointCloud(drive.resolve(drive.scans[i].file)));
    names.push_back(name);
    geometry::Pose3 pose = truth[i].pose;
    pose.translation() += Eigen::Vector3d(0.03 * (double(k % 3) - 1.0), 0.02, 0.0);
    poses.push_back(pose);
    true_poses.push_back(truth[i].pose);
    laz_files.push_back({{"file_name", "C:\\mandeye\\run1\\" + name}, {"fixed_x", k == 0}});
  }
  ASSERT_EQ(names.size(), 12u);
  writeReg(hd / "poses.reg", names, poses);
  const nlohmann::json mjs = {
      {"Session Settings",
       {{"poses_file_name", "C:\\mandeye\\run1\\poses.reg"}, {"initial_poses_file_name", "C:\\mandeye\\run1\\poses.reg"}}},
      {"loop_closure_edges", nlohmann::json::array()},
      {"laz_file_names", laz_files}};
  std::ofstream(hd / "run1.mjs") << mjs.dump(1);
  const CliRun laz_info = runMapstation({"info", (hd / "scan_lio_0.laz").string()});
  ASSERT_EQ(laz_info.exit_code, 0) << laz_info.err;
  EXPECT_NE(laz_info.out.find("LAZ 1.2 point format 1"), std::string::npos) << laz_info.out;

  // Imported into its own folder: the scans stay where they are.
  const fs::path session_dir = dir / "session";
  const CliRun made = runMapstation({"new", session_dir.string(), "--hdmapping", (hd / "run1.mjs").string()});
  ASSERT_EQ(made.exit_code, 0) << made.out << made.err;
  EXPECT_NE(made.out.find("scans: 12"), std::string::npos) << made.out;
  const Session s = loadSession(session_dir);
  ASSERT_EQ(s.scans.size(), 12u);
  EXPECT_EQ(s.scans[3].file, "../hdmapping_run/scan_lio_3.laz");
  EXPECT_TRUE(s.scans[3].initial->isApprox(poses[3], 1e-12));
  // Refused the second time, as `new` does without --force.
  const CliRun again = runMapstation({"new", session_dir.string(), "--hdmapping", (hd / "run1.mjs").string()});
  EXPECT_EQ(again.exit_code, 1);
  EXPECT_NE(again.err.find("--force"), std::string::npos) << again.err;
  EXPECT_EQ(runMapstation({"new", session_dir.string(), "--hdmapping", (hd / "run1.mjs").string(), "--force"}).exit_code,
            0);

  // The whole batch pipeline reads the LAZ scans.
  const CliRun batch = runMapstation({"--batch", session_dir.string(), "--json", (dir / "report.json").string()});
  ASSERT_EQ(batch.exit_code, 0) << batch.out << batch.err;
  const auto report = nlohmann::json::parse(test::readFileText(dir / "report.json"));
  for (const auto& step : report["steps"]) EXPECT_EQ(step["status"], "ok") << step.dump();
  const Session after = loadSession(session_dir);
  double worst = 0.0;
  for (std::size_t i = 0; i < after.scans.size(); ++i) {
    ASSERT_TRUE(after.scans[i].refined) << i;
    const geometry::Pose3 want = true_poses.front().inverse() * true_poses[i];
    const geometry::Pose3 got = after.scans.front().refined->inverse() * *after.scans[i].refined;
    worst = std::max(worst, (want.translation() - got.translation()).norm());
  }
  EXPECT_LT(worst, 0.10) << "refined keyframe positions against the truth";

  // What the operator's GUI shows of it: the map view rendered offscreen by the same renderer.
  const fs::path shot = dir / "hdmapping_map.png";
  const CliRun screenshot = runMapstation({"--screenshot", shot.string(), session_dir.string(), "--view", "map",
                                           "--size", "320x200"});
  ASSERT_EQ(screenshot.exit_code, 0) << screenshot.out << screenshot.err;
  EXPECT_GT(fs::file_size(shot), 1000u) << "a rendered PNG, not an empty file";

  // The merged map as LAZ (no extension allowlist in export --map).
  const CliRun map = runMapstation({"export", session_dir.string(), "--map", (dir / "map.laz").string(), "--voxel", "0.1"});
  ASSERT_EQ(map.exit_code, 0) << map.err;
  const auto cloud = io::readPointCloud(dir / "map.laz");
  EXPECT_GT(cloud.size(), 1000u);
  EXPECT_NE(map.out.find(std::to_string(cloud.size()) + " points from 12 scans"), std::string::npos) << map.out;
}

}  // namespace
}  // namespace mapstation::session
