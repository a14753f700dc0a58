// Trajectory text formats: TUM, KITTI, HDMapping trajectory_lio_*.csv and BALM alidarPose.csv.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <random>

#include "mapstation/io/trajectory_io.hpp"
#include "test_data.hpp"
#include "text_io_test_helpers.hpp"

namespace mapstation {
namespace {

geometry::Trajectory randomTrajectory(std::size_t n, double t0) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> step(0.01, 0.2);
  geometry::Trajectory trajectory;
  double t = t0;
  for (std::size_t i = 0; i < n; ++i) {
    t += step(rng);
    trajectory.push_back({t, test::randomPose(rng)});
  }
  return trajectory;
}

double pathLength(const geometry::Trajectory& trajectory) {
  double length = 0.0;
  for (std::size_t i = 1; i < trajectory.size(); ++i) {
    length += (trajectory[i].pose.translation() - trajectory[i - 1].pose.translation()).norm();
  }
  return length;
}

struct RoundTripCase {
  io::TrajectoryFormat format;
  const char* file_name;
  bool keeps_time;
};

class TextTrajectoryRoundTrip : public ::testing::TestWithParam<RoundTripCase> {};

TEST_P(TextTrajectoryRoundTrip, FullPrecisionBackAndDetectedFromContent) {
  const RoundTripCase c = GetParam();
  const auto dir = test::freshTempDir(std::string("trajectory_roundtrip_") + io::trajectoryFormatName(c.format));
  const auto file = dir / c.file_name;
  const auto trajectory = randomTrajectory(250, 1630577758.569490);
  io::writeTrajectory(file, trajectory, c.format);

  EXPECT_EQ(io::detectTrajectoryFormat(file), c.format);
  const auto back = io::readTrajectory(file);
  ASSERT_EQ(back.size(), trajectory.size());
  double worst = 0.0;
  for (std::size_t i = 0; i < trajectory.size(); ++i) {
    worst = std::max(worst, test::maxDifference(back[i].pose, trajectory[i].pose));
    EXPECT_TRUE(geometry::isValidPose(back[i].pose, 1e-12)) << i;
    if (c.keeps_time) {
      EXPECT_NEAR(back[i].t, trajectory[i].t, test::fewUlps(trajectory[i].t)) << i;
    } else {
      EXPECT_EQ(back[i].t, static_cast<double>(i));  // KITTI: the line index until times are applied
    }
  }
  // Only the quaternion / orthonormalization round-off remains, a few 1e-16 on unit entries.
  EXPECT_LT(worst, 1e-13);
}

INSTANTIATE_TEST_SUITE_P(
    AllFormats, TextTrajectoryRoundTrip,
    ::testing::Values(RoundTripCase{io::TrajectoryFormat::Tum, "traj_tum.txt", true},
                      RoundTripCase{io::TrajectoryFormat::Kitti, "poses_kitti.txt", false},
                      RoundTripCase{io::TrajectoryFormat::HdmappingLio, "trajectory_lio_0.csv", true},
                      RoundTripCase{io::TrajectoryFormat::Balm, "alidarPose.csv", true}),
    [](const auto& info) {
      std::string name = io::trajectoryFormatName(info.param.format);
      name.erase(std::remove(name.begin(), name.end(), '-'), name.end());
      return name;
    });

TEST(TextTrajectory, FormatNamesRoundTrip) {
  for (auto f : {io::TrajectoryFormat::Tum, io::TrajectoryFormat::Kitti, io::TrajectoryFormat::HdmappingLio,
                 io::TrajectoryFormat::Balm}) {
    EXPECT_EQ(io::trajectoryFormatFromName(io::trajectoryFormatName(f)), f);
  }
  EXPECT_EQ(io::trajectoryFormatFromName("LIO"), io::TrajectoryFormat::HdmappingLio);
  EXPECT_FALSE(io::trajectoryFormatFromName("euroc").has_value());
}

TEST(TextTrajectory, KittiTimesFileSetsTheTimesAndMustMatchTheCount) {
  const auto dir = test::freshTempDir("trajectory_kitti_times");
  auto trajectory = randomTrajectory(3, 0.0);
  io::writeTrajectory(dir / "poses.txt", trajectory, io::TrajectoryFormat::Kitti);
  auto back = io::readTrajectory(dir / "poses.txt");
  std::ofstream(dir / "times.txt") << "0.000000e+00\n1.037359e-01\n2.072000e-01\n";
  io::applyTimestamps(back, dir / "times.txt");
  EXPECT_DOUBLE_EQ(back[1].t, 0.1037359);
  EXPECT_DOUBLE_EQ(back[2].t, 0.2072);

  std::ofstream(dir / "short.txt") << "0\n0.1\n";
  test::expectIoError([&] { io::applyTimestamps(back, dir / "short.txt"); }, dir / "short.txt", "",
                      "has 2 timestamps but the trajectory has 3 poses");
  std::ofstream(dir / "backwards.txt") << "0\n0.2\n0.1\n";
  test::expectIoErrorAtLine([&] { io::applyTimestamps(back, dir / "backwards.txt"); }, dir / "backwards.txt", 3,
                            "timestamp goes backwards");
}

TEST(TextTrajectory, HdmappingLioWith17ColumnsAndFractionalNanoseconds) {
  const auto file = test::testDataFile("text/lio_17_columns.csv");
  EXPECT_EQ(io::detectTrajectoryFormat(file), io::TrajectoryFormat::HdmappingLio);
  const auto trajectory = io::readTrajectory(file);
  ASSERT_EQ(trajectory.size(), 2u);
  EXPECT_DOUBLE_EQ(trajectory[0].t, 548.348730180);
  EXPECT_NEAR(trajectory[1].t, 548.34873019, 1e-12);
  EXPECT_EQ(trajectory[0].pose.translation(), Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(trajectory[1].pose.translation(), Eigen::Vector3d(4, 5, 6));
  // The printed rotation (0.9999995, 0.001) is re-orthonormalized: about 0.001 rad about z.
  EXPECT_TRUE(geometry::isRotation(trajectory[1].pose.linear(), 1e-12));
  EXPECT_NEAR(geometry::rotationAngle(trajectory[1].pose.linear()), 0.001, 1e-6);
}

TEST(TextTrajectoryBadInput, WrongColumnCountNamesTheLine) {
  const auto file = test::testDataFile("text/tum_wrong_columns.txt");
  test::expectIoErrorAtLine([&] { io::readTrajectory(file, io::TrajectoryFormat::Tum); }, file, 4,
                            "expected 8 columns (t x y z qx qy qz qw), got 7");
  const auto lio = test::testDataFile("text/lio_wrong_columns.csv");
  test::expectIoErrorAtLine([&] { io::readTrajectory(lio); }, lio, 3, "expected 14 columns as in the header, got 13");
}

TEST(TextTrajectoryBadInput, NanInAPoseNamesTheLine) {
  const auto file = test::testDataFile("text/tum_nan.txt");
  test::expectIoErrorAtLine([&] { io::readTrajectory(file); }, file, 2, "non-finite value for y");
}

TEST(TextTrajectoryBadInput, NonNumericTokenNamesTheLine) {
  const auto file = test::testDataFile("text/kitti_non_numeric.txt");
  test::expectIoErrorAtLine([&] { io::readTrajectory(file); }, file, 2, "expected a number for r22, got 'abc'");
}

TEST(TextTrajectoryBadInput, TruncatedLastLineNamesTheLine) {
  const auto file = test::testDataFile("text/tum_truncated.txt");
  test::expectIoErrorAtLine([&] { io::readTrajectory(file); }, file, 3, "expected 8 columns");
  const auto balm = test::testDataFile("text/balm_truncated.csv");
  test::expectIoErrorAtLine([&] { io::readBalmPoses(balm); }, balm, 6,
                            "file ends after 2 of the 4 rows of the pose starting at line 5");
}

TEST(TextTrajectoryBadInput, MatrixThatIsNoRotationIsRefused) {
  const auto file = test::testDataFile("text/kitti_not_rotation.txt");
  test::expectIoErrorAtLine([&] { io::readTrajectory(file); }, file, 2, "rotation block is not a rotation");
}

TEST(TextTrajectoryBadInput, ZeroQuaternionIsRefused) {
  const auto file = test::testDataFile("text/tum_zero_quaternion.txt");
  test::expectIoErrorAtLine([&] { io::readTrajectory(file); }, file, 2, "quaternion has norm ~0");
}

TEST(TextTrajectoryBadInput, UndetectableContentAndMissingFile) {
  const auto dir = test::freshTempDir("trajectory_undetectable");
  std::ofstream(dir / "five.txt") << "# header\n1 2 3 4 5\n";
  test::expectIoErrorAtLine([&] { io::readTrajectory(dir / "five.txt"); }, dir / "five.txt", 2,
                            "cannot tell the trajectory format");
  const auto missing = dir / "missing.txt";
  test::expectIoError([&] { io::readTrajectory(missing); }, missing, "", "file does not exist");
}

TEST(TextTrajectory, WriterRefusesNonFinitePoses) {
  const auto dir = test::freshTempDir("trajectory_write_nan");
  auto trajectory = randomTrajectory(4, 0.0);
  trajectory[2].pose.translation().x() = std::numeric_limits<double>::infinity();
  test::expectIoError([&] { io::writeTrajectory(dir / "t.txt", trajectory, io::TrajectoryFormat::Tum); },
                      dir / "t.txt", "", "pose 2 has a non-finite value");
  EXPECT_FALSE(std::filesystem::exists(dir / "t.txt"));
}

TEST(TextTrajectoryRealData, EvoKitti00TrajectoriesAndTimes) {
  MAPSTATION_SHARED_DATA_OR_SKIP(folder, "lidar/evo_kitti00");
  for (const char* name : {"KITTI_00_gt.txt", "KITTI_00_ORB.txt", "KITTI_00_SPTAM.txt"}) {
    SCOPED_TRACE(name);
    EXPECT_EQ(io::detectTrajectoryFormat(folder / name), io::TrajectoryFormat::Kitti);
    const auto trajectory = io::readTrajectory(folder / name);
    EXPECT_EQ(trajectory.size(), 4541u);  // README: 4,541 poses each
  }
  auto gt = io::readTrajectory(folder / "KITTI_00_gt.txt");
  io::applyTimestamps(gt, folder / "KITTI_00_gt_times.txt");
  EXPECT_DOUBLE_EQ(gt[1].t, 0.1037359);
  EXPECT_NEAR(pathLength(gt), 3724.19, 0.01);  // README: full seq 00, 3,724.19 m
  EXPECT_NEAR(gt[1].pose.translation().z(), 0.8586941, 1e-12);
}

TEST(TextTrajectoryRealData, GtsamPointsContinuousTrajAsTum) {
  MAPSTATION_SHARED_DATA_OR_SKIP(file, "lidar/gtsam_points/continuous/traj.txt");
  EXPECT_EQ(io::detectTrajectoryFormat(file), io::TrajectoryFormat::Tum);
  const auto trajectory = io::readTrajectory(file);
  ASSERT_EQ(trajectory.size(), 2380u);  // README: 2,380 lines, 10 Hz, 44 m path
  EXPECT_NEAR(trajectory.front().t, 1647090478.400633, 1e-6);
  EXPECT_NEAR(trajectory.back().t - trajectory.front().t, 237.9, 0.1);
  EXPECT_NEAR(pathLength(trajectory), 44.0, 1.0);
}

TEST(TextTrajectoryRealData, BalmAlidarPoses) {
  MAPSTATION_SHARED_DATA_OR_SKIP(file, "lidar/balm_realworld_30_59/alidarPose.csv");
  EXPECT_EQ(io::detectTrajectoryFormat(file), io::TrajectoryFormat::Balm);
  const auto poses = io::readBalmPoses(file);
  ASSERT_EQ(poses.size(), 177u);  // README: the pose file is complete, 177 poses
  EXPECT_DOUBLE_EQ(poses.front().t, 1630577758.569490);
  EXPECT_NEAR(poses.back().t - poses.front().t, 88.0, 0.5);  // README: 88 s, 74.5 m
  EXPECT_NEAR(pathLength(poses), 74.5, 0.1);
  EXPECT_NEAR(poses.front().pose.translation().x(), -0.005801, 1e-12);
  // Window 30..59 (the scans copied): README says 12.9 m path.
  const geometry::Trajectory window(poses.begin() + 30, poses.begin() + 60);
  EXPECT_NEAR(pathLength(window), 12.9, 0.1);
}

}  // namespace
}  // namespace mapstation
