// Building a new session: scan patterns in natural order, the pose pairing rules, trajectory
// interpolation, the IMU copy and the refusal to overwrite.
#include <gtest/gtest.h>

#include <fstream>

#include "mapstation/io/error.hpp"
#include "mapstation/session/new_session.hpp"
#include "mapstation/session/scan_files.hpp"
#include "test_data.hpp"

namespace mapstation::session {
namespace {

namespace fs = std::filesystem;

void touch(const fs::path& file) { std::ofstream(file) << "not read by these tests\n"; }

// scan1 .. scanN.pcd plus a README, in a fresh folder.
fs::path scanFolder(const std::string& name, int count) {
  const auto dir = mapstation::test::freshTempDir(name);
  fs::create_directories(dir / "scans");
  for (int i = 1; i <= count; ++i) touch(dir / "scans" / ("scan" + std::to_string(i) + ".pcd"));
  touch(dir / "scans" / "README.md");
  return dir;
}

void writeTum(const fs::path& file, const std::vector<double>& times) {
  std::ofstream out(file);
  for (std::size_t i = 0; i < times.size(); ++i) {
    // x = 10 t, rotating about z by 0.1 rad a second: easy to interpolate by hand.
    const double a = 0.1 * times[i];
    out.precision(17);
    out << times[i] << " " << 10.0 * times[i] << " 0 0 0 0 " << std::sin(a / 2) << " " << std::cos(a / 2) << "\n";
  }
}

TEST(ScanFiles, NaturalOrder) {
  EXPECT_TRUE(naturalLess("scan9.pcd", "scan10.pcd"));
  EXPECT_FALSE(naturalLess("scan10.pcd", "scan9.pcd"));
  EXPECT_TRUE(naturalLess("a2b", "a02c"));
  EXPECT_TRUE(naturalLess("a2", "a02"));  // equal values: fewer leading zeros first, so the order is total
  EXPECT_FALSE(naturalLess("a02", "a2"));
  EXPECT_TRUE(naturalLess("full30", "full100"));
  EXPECT_TRUE(naturalLess("x", "x1"));
  EXPECT_FALSE(naturalLess("same", "same"));
  EXPECT_TRUE(naturalLess("run1/scan99999999999999999999998", "run1/scan99999999999999999999999"));
}

TEST(ScanFiles, ExpandsAPatternSortedNaturallySkippingOtherFiles) {
  const auto dir = scanFolder("scan_pattern", 12);
  touch(dir / "scans" / "extra.LAS");
  touch(dir / "scans" / "velodyne.bin");
  const ScanFileMatch pcd = expandScanPattern((dir / "scans" / "*.pcd").string());
  ASSERT_EQ(pcd.files.size(), 12u);
  EXPECT_EQ(pcd.files[8].filename(), "scan9.pcd");
  EXPECT_EQ(pcd.files[9].filename(), "scan10.pcd");
  EXPECT_EQ(pcd.skipped, 0u);
  const ScanFileMatch all = expandScanPattern((dir / "scans" / "*").string());
  EXPECT_EQ(all.files.size(), 14u);  // any cloud extension, any case
  EXPECT_EQ(all.skipped, 1u);        // README.md
  const ScanFileMatch folder = expandScanPattern((dir / "scans").string());
  EXPECT_EQ(folder.files.size(), 14u);
  EXPECT_EQ(expandScanPattern((dir / "scans" / "scan1?.pcd").string()).files.size(), 3u);
}

TEST(ScanFiles, FailsClearly) {
  const auto dir = scanFolder("scan_pattern_bad", 2);
  EXPECT_THROW(expandScanPattern((dir / "scans" / "*.ply").string()), io::IoError);
  EXPECT_THROW(expandScanPattern((dir / "nowhere" / "*.pcd").string()), io::IoError);
  EXPECT_THROW(expandScanPattern((dir / "s*" / "*.pcd").string()), io::IoError);
}

TEST(ScanFiles, LazScansAreKept) {
  const auto dir = scanFolder("scan_pattern_laz", 2);
  touch(dir / "scans" / "scan3.laz");
  touch(dir / "scans" / "scan4.LAZ");
  const ScanFileMatch laz = expandScanPattern((dir / "scans" / "*.laz").string());
  ASSERT_EQ(laz.files.size(), 1u);
  EXPECT_EQ(laz.files[0].filename(), "scan3.laz");
  const ScanFileMatch all = expandScanPattern((dir / "scans" / "*").string());
  EXPECT_EQ(all.files.back().filename(), "scan4.LAZ");
  EXPECT_EQ(all.skipped, 1u);  // README.md
}

TEST(InitialPoses, NumberInFileName) {
  EXPECT_EQ(numberInFileName("full30.pcd"), 30);
  EXPECT_EQ(numberInFileName("/a/b7/scan_0007_b.ply"), 7);
  EXPECT_EQ(numberInFileName("dir/2021/left.pcd"), std::nullopt);
}

TEST(InitialPoses, InterpolatesTranslationLinearlyAndRotationBySlerp) {
  geometry::Trajectory trajectory;
  trajectory.push_back({1.0, geometry::poseFromRodrigues({0, 0, 0}, {0, 0, 0})});
  trajectory.push_back({3.0, geometry::poseFromRodrigues({2, 4, 0}, {0, 0, 1.0})});
  const auto mid = interpolatePose(trajectory, 1.5);
  ASSERT_TRUE(mid);
  EXPECT_NEAR(mid->translation().x(), 0.5, 1e-12);
  EXPECT_NEAR(mid->translation().y(), 1.0, 1e-12);
  EXPECT_NEAR(geometry::rotationAngle(mid->linear()), 0.25, 1e-12);
  EXPECT_TRUE(interpolatePose(trajectory, 3.0)->isApprox(trajectory[1].pose, 1e-12));
  EXPECT_FALSE(interpolatePose(trajectory, 0.999));
  EXPECT_FALSE(interpolatePose(trajectory, 3.001));
}

TEST(InitialPoses, PairingRulesForAListWithMorePosesThanScans) {
  const auto dir = scanFolder("pairing", 3);  // scan1..scan3
  writeTum(dir / "traj.txt", {0.0, 1.0, 2.0, 3.0, 4.0});
  const auto scans = expandScanPattern((dir / "scans" / "*.pcd").string()).files;
  EXPECT_THROW(posesForScans(dir / "traj.txt", scans), io::IoError);  // 5 poses, 3 scans, no rule

  PoseMatchingOptions first;
  first.first_pose = 2;
  const ScanPoses from2 = posesForScans(dir / "traj.txt", scans, first);
  ASSERT_EQ(from2.poses.size(), 3u);
  EXPECT_NEAR(from2.poses[0].translation().x(), 20.0, 1e-9);
  EXPECT_NEAR(from2.poses[2].translation().x(), 40.0, 1e-9);
  EXPECT_EQ(from2.times, (std::vector<double>{2.0, 3.0, 4.0}));
  EXPECT_EQ(from2.poses_in_file, 5u);
  first.first_pose = 3;  // needs poses 3..5
  EXPECT_THROW(posesForScans(dir / "traj.txt", scans, first), io::IoError);

  PoseMatchingOptions by_name;
  by_name.pose_index_from_name = true;
  const ScanPoses named = posesForScans(dir / "traj.txt", scans, by_name);
  EXPECT_NEAR(named.poses[0].translation().x(), 10.0, 1e-9);  // scan1 -> pose 1
  EXPECT_NEAR(named.poses[2].translation().x(), 30.0, 1e-9);
  EXPECT_NE(named.rule.find("number in the file name"), std::string::npos);

  PoseMatchingOptions both = by_name;
  both.first_pose = 0;
  EXPECT_THROW(posesForScans(dir / "traj.txt", scans, both), io::IoError);
}

TEST(InitialPoses, RegFilesPairByFileName) {
  const auto dir = scanFolder("pairing_reg", 2);
  std::ofstream(dir / "poses.reg") << "2\nscan2.pcd\n1 0 0 5\n0 1 0 0\n0 0 1 0\n0 0 0 1\n"
                                      "scan1.pcd\n1 0 0 7\n0 1 0 0\n0 0 1 0\n0 0 0 1\n";
  const auto scans = expandScanPattern((dir / "scans" / "*.pcd").string()).files;
  const ScanPoses p = posesForScans(dir / "poses.reg", scans);
  EXPECT_EQ(p.rule, "by file name");
  EXPECT_EQ(p.poses[0].translation().x(), 7.0);
  EXPECT_EQ(p.poses[1].translation().x(), 5.0);
  EXPECT_TRUE(p.times.empty());
}

TEST(NewSession, FromATrajectoryWithTimestampsAndAnImu) {
  const auto dir = scanFolder("new_traj", 3);
  writeTum(dir / "traj.txt", {0.0, 1.0, 2.0, 3.0});
  std::ofstream(dir / "times.txt") << "# scan times\n0.5\n1.25\n3.0\n";
  std::ofstream(dir / "imu.txt") << "0.00 0 0 9.81 0 0 0\n0.01 0 0 9.81 0 0 0.1\n0.02 0 0 9.81 0 0 0.2\n";
  NewSessionOptions options;
  options.session_dir = dir / "session";
  options.scans = (dir / "scans" / "*.pcd").string();
  options.trajectory = dir / "traj.txt";
  options.timestamps = dir / "times.txt";
  options.imu = dir / "imu.txt";
  const NewSessionResult r = createNewSession(options);
  EXPECT_EQ(r.imu_samples, 3u);
  EXPECT_FALSE(r.replaced_existing);

  const Session s = loadSession(dir / "session");
  ASSERT_EQ(s.scans.size(), 3u);
  EXPECT_EQ(s.scans[0].file, "../scans/scan1.pcd");  // referenced, not copied
  EXPECT_EQ(s.scans[1].t_begin, 1.25);
  EXPECT_EQ(s.scans[1].t_end, 1.25);
  EXPECT_NEAR(s.scans[1].initial->translation().x(), 12.5, 1e-9);
  EXPECT_NEAR(geometry::rotationAngle(s.scans[1].initial->linear()), 0.125, 1e-9);
  EXPECT_EQ(s.imu_file, "imu.csv");
  EXPECT_TRUE(fs::exists(dir / "session" / "imu.csv"));
  EXPECT_NE(r.summary().find("scans: 3 (3 pcd)\n"), std::string::npos) << r.summary();
  EXPECT_NE(r.summary().find("IMU: 3 samples"), std::string::npos) << r.summary();

  // A scan time outside the trajectory fails before anything is written.
  std::ofstream(dir / "times.txt") << "0.5\n1.25\n3.5\n";
  options.force = true;
  const std::string before = [&] {
    std::ifstream in(dir / "session" / "session.json");
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  }();
  EXPECT_THROW(createNewSession(options), io::IoError);
  std::ifstream in(dir / "session" / "session.json");
  EXPECT_EQ(std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>()), before);
}

TEST(NewSession, RefusesToReplaceASessionWithoutForce) {
  const auto dir = scanFolder("new_force", 2);
  NewSessionOptions options;
  options.session_dir = dir / "session";
  options.scans = (dir / "scans").string();
  createNewSession(options);
  EXPECT_THROW(createNewSession(options), io::IoError);
  options.force = true;
  const NewSessionResult r = createNewSession(options);
  EXPECT_TRUE(r.replaced_existing);
  EXPECT_TRUE(fs::exists(dir / "session" / kSessionBackupFileName));
  EXPECT_FALSE(loadSession(dir / "session").scans[0].initial.has_value());
}

TEST(NewSession, ValidatesOptionCombinations) {
  NewSessionOptions o;
  o.session_dir = "s";
  o.scans = "*.pcd";
  EXPECT_EQ(o.validate(), "");
  o.trajectory = "t.txt";
  EXPECT_NE(o.validate(), "");  // needs timestamps
  o.timestamps = "times.txt";
  EXPECT_EQ(o.validate(), "");
  o.poses = "p.txt";
  EXPECT_NE(o.validate(), "");  // poses and trajectory
  o.trajectory.clear();
  o.pose_matching.first_pose = 1;
  o.pose_matching.pose_index_from_name = true;
  EXPECT_NE(o.validate(), "");
  EXPECT_THROW(createNewSession(o), std::invalid_argument);
}

}  // namespace
}  // namespace mapstation::session
