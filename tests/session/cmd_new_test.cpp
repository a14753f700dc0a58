// `mapstation new` end to end: the built binary on the real BALM keyframes (30 scans, 177 poses
// of which pose k belongs to full{k}.pcd), and its error lines and exit codes.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>

#include "mapstation/io/trajectory_io.hpp"
#include "mapstation/session/session.hpp"
#include "run_mapstation.hpp"
#include "test_data.hpp"

namespace mapstation::session {
namespace {

namespace fs = std::filesystem;

using mapstation::test::CliRun;
using mapstation::test::runMapstation;

std::size_t lineCount(const std::string& s) { return static_cast<std::size_t>(std::count(s.begin(), s.end(), '\n')); }

TEST(CmdNew, BalmKeyframesWithPosesPairedByTheNumberInTheName) {
  MAPSTATION_SHARED_DATA_OR_SKIP(balm, "lidar/balm_realworld_30_59");
  const auto dir = mapstation::test::freshTempDir("cmd_new_balm");
  const CliRun run = runMapstation({"new", (dir / "by_name").string(), "--scans", (balm / "*.pcd").string(), "--poses",
                                 (balm / "alidarPose.csv").string(), "--pose-index-from-name"});
  ASSERT_EQ(run.exit_code, 0) << run.out << run.err;
  EXPECT_NE(run.out.find("scans: 30 (30 pcd)"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("initial poses: 30 of 177"), std::string::npos) << run.out;

  const Session s = loadSession(dir / "by_name");
  ASSERT_EQ(s.scans.size(), 30u);
  EXPECT_EQ(fs::path(s.scans.front().file).filename(), "full30.pcd");
  EXPECT_EQ(fs::path(s.scans[9].file).filename(), "full39.pcd");
  EXPECT_EQ(fs::path(s.scans.back().file).filename(), "full59.pcd");
  EXPECT_TRUE(fs::path(s.scans.front().file).is_relative());
  EXPECT_TRUE(fs::exists(s.resolve(s.scans.front().file)));  // referenced where it is, not copied
  EXPECT_FALSE(fs::exists(dir / "by_name" / "full30.pcd"));

  const geometry::Trajectory balm_poses = io::readBalmPoses(balm / "alidarPose.csv");
  ASSERT_EQ(balm_poses.size(), 177u);
  for (std::size_t i = 0; i < s.scans.size(); ++i) {
    ASSERT_TRUE(s.scans[i].initial.has_value());
    EXPECT_TRUE(s.scans[i].initial->isApprox(balm_poses[30 + i].pose, 1e-12)) << "scan " << i;
    EXPECT_EQ(s.scans[i].t_begin, balm_poses[30 + i].t);
  }
  // Keyframes every 0.5 s (README).
  EXPECT_NEAR(s.scans[1].t_begin - s.scans[0].t_begin, 0.5, 0.05);

  // --first-pose 30 is the same pairing, said differently.
  const CliRun first = runMapstation({"new", (dir / "first").string(), "--scans", (balm / "*.pcd").string(), "--poses",
                                   (balm / "alidarPose.csv").string(), "--first-pose", "30"});
  ASSERT_EQ(first.exit_code, 0) << first.out << first.err;
  const Session f = loadSession(dir / "first");
  for (std::size_t i = 0; i < s.scans.size(); ++i) {
    EXPECT_EQ(f.scans[i].initial->matrix(), s.scans[i].initial->matrix());
  }
}

TEST(CmdNew, BalmWithoutAPairingRuleFailsWithOneLine) {
  MAPSTATION_SHARED_DATA_OR_SKIP(balm, "lidar/balm_realworld_30_59");
  const auto dir = mapstation::test::freshTempDir("cmd_new_balm_norule");
  const CliRun run = runMapstation(
      {"new", (dir / "s").string(), "--scans", (balm / "*.pcd").string(), "--poses", (balm / "alidarPose.csv").string()});
  EXPECT_EQ(run.exit_code, 1) << run.out << run.err;
  EXPECT_EQ(run.out, "");
  EXPECT_EQ(lineCount(run.err), 1u) << run.err;
  EXPECT_NE(run.err.find("alidarPose.csv"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("177 poses for 30 scans"), std::string::npos) << run.err;
  EXPECT_FALSE(fs::exists(dir / "s" / "session.json"));
}

TEST(CmdNew, RefusesToOverwriteWithoutForce) {
  const auto dir = mapstation::test::freshTempDir("cmd_new_force");
  fs::create_directories(dir / "scans");
  std::ofstream(dir / "scans" / "a.pcd") << "x";
  std::ofstream(dir / "scans" / "b.ply") << "x";
  const std::vector<std::string> args = {"new", (dir / "s").string(), "--scans", (dir / "scans").string()};
  ASSERT_EQ(runMapstation(args).exit_code, 0);
  const CliRun again = runMapstation(args);
  EXPECT_EQ(again.exit_code, 1) << again.out << again.err;
  EXPECT_EQ(again.out, "");
  EXPECT_EQ(lineCount(again.err), 1u) << again.err;
  EXPECT_NE(again.err.find("already exists"), std::string::npos) << again.err;
  std::vector<std::string> forced = args;
  forced.push_back("--force");
  const CliRun replaced = runMapstation(forced);
  EXPECT_EQ(replaced.exit_code, 0) << replaced.out << replaced.err;
  EXPECT_NE(replaced.out.find("replaced"), std::string::npos) << replaced.out;
  EXPECT_EQ(loadSession(dir / "s").scans.size(), 2u);
}

TEST(CmdNew, BadInputsExitOneNamingTheFileAndBadUsageExitsTwo) {
  const auto dir = mapstation::test::freshTempDir("cmd_new_errors");
  fs::create_directories(dir / "scans");
  std::ofstream(dir / "scans" / "a.pcd") << "x";
  std::ofstream(dir / "imu.csv") << "0.0 0 0 9.81 0 0\n";  // 6 columns instead of 7
  const CliRun imu = runMapstation({"new", (dir / "s").string(), "--scans", (dir / "scans" / "*.pcd").string(), "--imu",
                                 (dir / "imu.csv").string()});
  EXPECT_EQ(imu.exit_code, 1) << imu.out << imu.err;
  EXPECT_EQ(imu.out, "");
  EXPECT_EQ(lineCount(imu.err), 1u) << imu.err;
  EXPECT_NE(imu.err.find("imu.csv"), std::string::npos) << imu.err;
  EXPECT_FALSE(fs::exists(dir / "s" / "session.json"));

  const CliRun none = runMapstation({"new", (dir / "s").string(), "--scans", (dir / "scans" / "*.las").string()});
  EXPECT_EQ(none.exit_code, 1) << none.out << none.err;
  EXPECT_NE(none.err.find("no files match"), std::string::npos) << none.err;

  EXPECT_EQ(runMapstation({"new", (dir / "s").string()}).exit_code, 2);  // --scans missing
  EXPECT_EQ(runMapstation({"new", (dir / "s").string(), "--scans", "x", "--bogus"}).exit_code, 2);
  EXPECT_EQ(runMapstation({"new", (dir / "s").string(), "--scans", "x", "--first-pose", "-1", "--poses", "p"}).exit_code, 2);
}

}  // namespace
}  // namespace mapstation::session
