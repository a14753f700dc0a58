// `mapstation new` end to end: the built binary on the real BALM keyframes (30 scans, 177 poses
// of which pose k belongs to full{k}.pcd), and its error lines and exit codes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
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

TEST(CmdNew, HkuFastLio2OdometryWithTimesAndTheLoopClosedPosesAsInitial) {
  MAPSTATION_SHARED_DATA_OR_SKIP(hku, "lidar/hku_mb_keyframes");
  const auto dir = mapstation::test::freshTempDir("cmd_new_hku_odometry");
  const CliRun run = runMapstation({"new", (dir / "s").string(), "--scans", (hku / "Scans" / "*.pcd").string(),
                                    "--odometry", (hku / "odom_poses.txt").string(), "--timestamps",
                                    (hku / "times.txt").string(), "--poses", (hku / "optimized_poses.txt").string()});
  ASSERT_EQ(run.exit_code, 0) << run.out << run.err;
  EXPECT_NE(run.out.find("odometry: 457 of 457 in the file, in order (kitti); 456 odometry edges"), std::string::npos)
      << run.out;
  EXPECT_NE(run.out.find("initial poses: 457 of 457"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("scan times: 457"), std::string::npos) << run.out;

  const Session s = loadSession(dir / "s");
  const geometry::Trajectory odom = io::readTrajectory(hku / "odom_poses.txt", io::TrajectoryFormat::Kitti);
  const geometry::Trajectory optimized = io::readTrajectory(hku / "optimized_poses.txt", io::TrajectoryFormat::Kitti);
  ASSERT_EQ(s.scans.size(), 457u);
  ASSERT_EQ(s.edges.size(), 456u);
  for (std::size_t i : {std::size_t{0}, std::size_t{200}, std::size_t{456}}) {
    EXPECT_TRUE(s.scans[i].odometry->isApprox(odom[i].pose, 1e-9)) << i;
    EXPECT_TRUE(s.scans[i].initial->isApprox(optimized[i].pose, 1e-9)) << i;
  }
  EXPECT_TRUE(std::isfinite(s.scans[0].t_end));
  // Keyframe steps of about 0.2 m: the edges are a few millimetres certain (the floor plus
  // 1 % of the step), not the sub-millimetre of a registration's JᵀJ.
  const double sigma = 1.0 / std::sqrt(s.edges[100].information(0, 0));
  EXPECT_GT(sigma, 0.005);
  EXPECT_LT(sigma, 0.02);

  // The pose graph runs on it without the odometry step.
  const CliRun graph = runMapstation({"--batch", (dir / "s").string(), "--steps", "posegraph"});
  EXPECT_EQ(graph.exit_code, 0) << graph.out << graph.err;
  EXPECT_TRUE(loadSession(dir / "s").scans[456].optimized.has_value());
}

TEST(CmdNew, BadOdometryExitsOneNamingTheFileAndWritesNothing) {
  const auto dir = mapstation::test::freshTempDir("cmd_new_odometry_errors");
  fs::create_directories(dir / "scans");
  for (int i = 0; i < 3; ++i) std::ofstream(dir / "scans" / ("s" + std::to_string(i) + ".pcd")) << "x";
  std::ofstream(dir / "short.tum") << "0 0 0 0 0 0 0 1\n1 1 0 0 0 0 0 1\n";
  std::ofstream(dir / "nan.tum") << "0 0 0 0 0 0 0 1\n1 nan 0 0 0 0 0 1\n2 2 0 0 0 0 0 1\n";
  const auto runWith = [&](const std::string& file) {
    return runMapstation({"new", (dir / "s").string(), "--scans", (dir / "scans" / "*.pcd").string(), "--odometry",
                          (dir / file).string()});
  };
  for (const auto& [file, problem] : {std::pair<std::string, std::string>{"short.tum", "2 poses for 3 scans"},
                                      {"missing.tum", "missing.tum"},
                                      {"nan.tum", "nan.tum"}}) {
    const CliRun run = runWith(file);
    EXPECT_EQ(run.exit_code, 1) << file << ": " << run.out << run.err;
    EXPECT_EQ(run.out, "") << file;
    EXPECT_EQ(lineCount(run.err), 1u) << run.err;
    EXPECT_NE(run.err.find(file), std::string::npos) << run.err;
    EXPECT_NE(run.err.find(problem), std::string::npos) << run.err;
    EXPECT_FALSE(fs::exists(dir / "s")) << file;
  }
  // Usage errors: both odometry forms, a trajectory without times, a zero floor.
  const std::vector<std::string> base = {"new", (dir / "s").string(), "--scans", (dir / "scans" / "*.pcd").string()};
  auto with = [&](std::vector<std::string> extra) {
    std::vector<std::string> args = base;
    args.insert(args.end(), extra.begin(), extra.end());
    return runMapstation(args);
  };
  EXPECT_EQ(with({"--odometry", "a.tum", "--odometry-trajectory", "b.tum", "--timestamps", "t.txt"}).exit_code, 2);
  EXPECT_EQ(with({"--odometry-trajectory", "b.tum"}).exit_code, 2);
  EXPECT_EQ(with({"--odometry", "a.tum", "--drift-translation-floor", "0"}).exit_code, 2);
  EXPECT_EQ(with({"--odometry", "a.tum", "--drift-translation-per-metre", "-0.1"}).exit_code, 2);
  const CliRun help = runMapstation({"new", "--help"});
  EXPECT_NE(help.out.find("--odometry FILE"), std::string::npos) << help.out;
  EXPECT_NE(help.out.find("--drift-rotation-per-radian"), std::string::npos) << help.out;
}

}  // namespace
}  // namespace mapstation::session
