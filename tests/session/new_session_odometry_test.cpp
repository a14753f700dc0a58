// `createNewSession` with an imported odometry: the pose set, the chain of odometry edges, the
// pairing rules shared with --poses, interpolation like --trajectory, and clear refusals of bad
// files with nothing written.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "io_error_expectations.hpp"
#include "mapstation/io/error.hpp"
#include "mapstation/session/new_session.hpp"
#include "test_data.hpp"

namespace mapstation::session {
namespace {

namespace fs = std::filesystem;

// scan1 .. scanN.pcd (not read by createNewSession) in a fresh folder.
fs::path scanFolder(const std::string& name, int count) {
  const auto dir = mapstation::test::freshTempDir(name);
  fs::create_directories(dir / "scans");
  for (int i = 1; i <= count; ++i) std::ofstream(dir / "scans" / ("scan" + std::to_string(i) + ".pcd")) << "x\n";
  return dir;
}

// Pose k: 1.5 m along x per step, turning 0.2 rad a step about z; TUM with time 10 + k.
void writeOdometryTum(const fs::path& file, int count, int first = 0) {
  std::ofstream out(file);
  out.precision(17);
  for (int k = first; k < first + count; ++k) {
    const double a = 0.2 * k;
    out << 10.0 + k << " " << 1.5 * k << " 0 0 0 0 " << std::sin(a / 2) << " " << std::cos(a / 2) << "\n";
  }
}

NewSessionOptions optionsFor(const fs::path& dir) {
  NewSessionOptions o;
  o.session_dir = dir / "session";
  o.scans = (dir / "scans" / "*.pcd").string();
  return o;
}

TEST(NewSessionOdometry, BecomesTheOdometryPoseSetAndAChainOfEdges) {
  const auto dir = scanFolder("new_odom", 4);
  writeOdometryTum(dir / "odom.tum", 4);
  NewSessionOptions options = optionsFor(dir);
  options.odometry = dir / "odom.tum";
  const NewSessionResult r = createNewSession(options);

  const Session s = loadSession(dir / "session");
  ASSERT_EQ(s.scans.size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_FALSE(s.scans[i].initial.has_value());
    ASSERT_TRUE(s.scans[i].odometry.has_value());
    EXPECT_NEAR(s.scans[i].odometry->translation().x(), 1.5 * i, 1e-12);
    EXPECT_NEAR(geometry::rotationAngle(s.scans[i].odometry->linear()), 0.2 * i, 1e-9);
    EXPECT_EQ(s.scans[i].t_end, 10.0 + i);  // a timestamped file dates the scans
  }
  ASSERT_EQ(s.edges.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    const PoseGraphEdge& e = s.edges[i];
    EXPECT_EQ(e.kind, "odometry");
    EXPECT_EQ(e.from, s.scans[i].id);
    EXPECT_EQ(e.to, s.scans[i + 1].id);
    EXPECT_TRUE(e.measurement.isApprox(geometry::relativePose(*s.scans[i].odometry, *s.scans[i + 1].odometry), 1e-9));
    // 1.5 m steps with the default model: σt² = 0.005² + 0.015².
    EXPECT_NEAR(e.information(0, 0), 1.0 / (0.005 * 0.005 + 0.015 * 0.015), 1e-3);
  }
  EXPECT_NE(r.summary().find("initial poses: none\n"), std::string::npos) << r.summary();
  EXPECT_NE(r.summary().find("odometry: 4 of 4 in the file, in order (tum); 3 odometry edges (drift 1 %/m"),
            std::string::npos)
      << r.summary();
  EXPECT_EQ(s.settings["new"]["odometry_rule"], "in order (tum)");
  EXPECT_DOUBLE_EQ(s.settings["new"]["drift"]["translation_per_metre"].get<double>(), 0.01);
}

TEST(NewSessionOdometry, WithInitialPosesAndTheSharedPairingRuleAndACustomDrift) {
  const auto dir = scanFolder("new_odom_both", 3);
  writeOdometryTum(dir / "odom.tum", 6);  // 6 poses; scans 1..3 take poses 1..3 by name
  {
    std::ofstream kitti(dir / "initial.kitti");
    for (int k = 0; k < 6; ++k) kitti << "1 0 0 " << k << " 0 1 0 " << 2 * k << " 0 0 1 0\n";
  }
  NewSessionOptions options = optionsFor(dir);
  options.poses = dir / "initial.kitti";
  options.odometry = dir / "odom.tum";
  options.pose_matching.pose_index_from_name = true;
  options.drift.translation_per_metre = 0.05;
  createNewSession(options);
  const Session s = loadSession(dir / "session");
  for (std::size_t i = 0; i < 3; ++i) {
    const double k = static_cast<double>(i + 1);
    EXPECT_NEAR(s.scans[i].initial->translation().y(), 2.0 * k, 1e-12);
    EXPECT_NEAR(s.scans[i].odometry->translation().x(), 1.5 * k, 1e-12);
  }
  ASSERT_EQ(s.edges.size(), 2u);
  EXPECT_NEAR(s.edges[0].information(0, 0), 1.0 / (0.005 * 0.005 + 0.075 * 0.075), 1e-6);
}

TEST(NewSessionOdometry, ATrajectoryIsInterpolatedAtTheTimestamps) {
  const auto dir = scanFolder("new_odom_traj", 2);
  writeOdometryTum(dir / "odom.tum", 5);  // t = 10..14
  std::ofstream(dir / "times.txt") << "10.5\n12.0\n";
  NewSessionOptions options = optionsFor(dir);
  options.odometry_trajectory = dir / "odom.tum";
  options.timestamps = dir / "times.txt";
  const NewSessionResult r = createNewSession(options);
  const Session s = loadSession(dir / "session");
  EXPECT_NEAR(s.scans[0].odometry->translation().x(), 0.75, 1e-9);
  EXPECT_NEAR(s.scans[1].odometry->translation().x(), 3.0, 1e-9);
  EXPECT_EQ(s.scans[0].t_end, 10.5);
  EXPECT_EQ(s.edges.size(), 1u);
  EXPECT_NE(r.summary().find("odometry: 2 of 5 in the file, interpolated at the scan times (tum)"), std::string::npos)
      << r.summary();
}

TEST(NewSessionOdometry, BadFilesFailNamingTheFileAndWriteNothing) {
  const auto dir = scanFolder("new_odom_bad", 4);
  NewSessionOptions options = optionsFor(dir);
  const auto expectRefused = [&](const fs::path& file, const std::string& problem) {
    options.odometry = file;
    test::expectIoErrorWhere([&] { createNewSession(options); }, file, problem, "", test::LocationMatch::Prefix);
    EXPECT_FALSE(fs::exists(dir / "session")) << file;
  };
  writeOdometryTum(dir / "short.tum", 3);
  expectRefused(dir / "short.tum", "has 3 poses for 4 scans");
  expectRefused(dir / "missing.tum", "");
  writeOdometryTum(dir / "nan.tum", 4);
  {
    std::ofstream nan(dir / "nan.tum", std::ios::app);
    nan << "20 nan 0 0 0 0 0 1\n";
  }
  options.pose_matching.first_pose = 0;  // 5 lines for 4 scans: the NaN is read, not skipped
  test::expectIoErrorWhere([&] { options.odometry = dir / "nan.tum"; createNewSession(options); }, dir / "nan.tum", "",
                           "", test::LocationMatch::Prefix);
  EXPECT_FALSE(fs::exists(dir / "session"));
}

TEST(NewSessionOdometry, ValidatesOptionCombinations) {
  NewSessionOptions o;
  o.session_dir = "s";
  o.scans = "*.pcd";
  o.odometry = "odom.tum";
  EXPECT_EQ(o.validate(), "");
  o.pose_matching.first_pose = 2;  // a pairing rule applies to --odometry as well
  EXPECT_EQ(o.validate(), "");
  o.odometry_trajectory = "traj.tum";
  EXPECT_NE(o.validate().find("not both"), std::string::npos);
  o.odometry.clear();
  o.pose_matching.first_pose.reset();
  EXPECT_NE(o.validate().find("timestamps"), std::string::npos);
  o.timestamps = "times.txt";
  EXPECT_EQ(o.validate(), "");
  o.drift.rotation_floor = 0.0;
  EXPECT_NE(o.validate().find("rotation_floor"), std::string::npos);
  EXPECT_THROW(createNewSession(o), std::invalid_argument);
}

}  // namespace
}  // namespace mapstation::session
