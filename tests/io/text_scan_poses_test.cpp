// Per-scan pose lists: RESSO .reg and HDMapping .mri / .mrp.
#include <gtest/gtest.h>

#include <random>

#include "mapstation/io/scan_poses_io.hpp"
#include "test_data.hpp"
#include "text_io_test_helpers.hpp"

namespace mapstation {
namespace {

std::vector<io::ScanPose> randomScanPoses(std::size_t n) {
  std::mt19937 rng(3);
  std::vector<io::ScanPose> poses;
  for (std::size_t i = 0; i < n; ++i) poses.push_back({"scan_lio_" + std::to_string(i) + ".laz", test::randomPose(rng, 500.0)});
  poses.back().file = "folder with blanks/last scan.laz";  // our reader takes the whole line
  return poses;
}

TEST(TextScanPoses, RoundTripForEveryExtension) {
  const auto dir = test::freshTempDir("scan_poses_roundtrip");
  const auto poses = randomScanPoses(40);
  for (const char* name : {"poses.reg", "lio_initial_poses.mri", "poses.mrp"}) {
    SCOPED_TRACE(name);
    io::writeScanPoses(dir / name, poses);
    const auto back = io::readScanPoses(dir / name);
    ASSERT_EQ(back.size(), poses.size());
    for (std::size_t i = 0; i < poses.size(); ++i) {
      EXPECT_EQ(back[i].file, poses[i].file);
      EXPECT_EQ(back[i].pose.translation(), poses[i].pose.translation()) << i;
      EXPECT_LT(test::maxDifference(back[i].pose, poses[i].pose), 1e-14) << i;
    }
  }
}

TEST(TextScanPoses, EmptyListRoundTrips) {
  const auto dir = test::freshTempDir("scan_poses_empty");
  io::writeScanPoses(dir / "none.reg", {});
  EXPECT_TRUE(io::readScanPoses(dir / "none.reg").empty());
}

TEST(TextScanPoses, SixSignificantDigitsAreReorthonormalized) {
  // As HDMapping's save_poses writes them (default stream precision).
  const auto file = test::testDataFile("text/hdmapping_6digits.mri");
  const auto poses = io::readScanPoses(file);
  ASSERT_EQ(poses.size(), 2u);
  EXPECT_EQ(poses[0].file, "scan_lio_0.laz");
  EXPECT_EQ(poses[1].file, "scan_lio_1.laz");
  EXPECT_EQ(poses[0].pose.translation(), Eigen::Vector3d(1.5, -2.25, 0.125));
  EXPECT_EQ(poses[1].pose.translation(), Eigen::Vector3d(10.1235, 20.5, -3));
  for (const auto& p : poses) EXPECT_TRUE(geometry::isRotation(p.pose.linear(), 1e-12));
  // Written from Rx(0.1) Ry(-0.2) Rz(0.3): the projection stays within print rounding of it.
  const Eigen::Matrix3d expected = geometry::rotationFromTaitBryan({0.1, -0.2, 0.3});
  EXPECT_LT((poses[0].pose.linear() - expected).cwiseAbs().maxCoeff(), 1e-5);
}

TEST(TextScanPosesBadInput, CountLargerThanTheEntries) {
  const auto file = test::testDataFile("text/mri_count_too_large.mri");
  test::expectIoErrorAtLine([&] { io::readScanPoses(file); }, file, 11,
                            "file ends inside scan 3 of the 3 announced on line 1");
}

TEST(TextScanPosesBadInput, AbsurdCountIsRefusedBeforeAllocating) {
  const auto file = test::testDataFile("text/mri_absurd_count.mri");
  test::expectIoErrorAtLine([&] { io::readScanPoses(file); }, file, 1, "scan count 4000000000 needs");
}

TEST(TextScanPosesBadInput, CountSmallerThanTheEntries) {
  const auto file = test::testDataFile("text/reg_extra_entries.reg");
  test::expectIoErrorAtLine([&] { io::readScanPoses(file); }, file, 7, "unexpected content after the 1 scans");
}

TEST(TextScanPosesBadInput, ShortMatrixRowNamesTheLine) {
  const auto file = test::testDataFile("text/reg_short_matrix.reg");
  test::expectIoErrorAtLine([&] { io::readScanPoses(file); }, file, 9,
                            "expected 4 numbers in row 2 of the matrix of 'b.laz' (line 7), got 3");
}

TEST(TextScanPosesBadInput, NanAndNonNumericNameTheLine) {
  const auto nan_file = test::testDataFile("text/reg_nan.reg");
  test::expectIoErrorAtLine([&] { io::readScanPoses(nan_file); }, nan_file, 4, "non-finite value for m13");
  const auto word_file = test::testDataFile("text/reg_non_numeric.reg");
  test::expectIoErrorAtLine([&] { io::readScanPoses(word_file); }, word_file, 5,
                            "expected a number for m22, got 'one'");
}

TEST(TextScanPosesBadInput, MissingFileAndBadNamesOnWrite) {
  const auto dir = test::freshTempDir("scan_poses_bad");
  test::expectIoError([&] { io::readScanPoses(dir / "absent.reg"); }, dir / "absent.reg", "", "file does not exist");
  std::vector<io::ScanPose> poses = {{"two\nlines.laz", geometry::Pose3::Identity()}};
  test::expectIoError([&] { io::writeScanPoses(dir / "bad.reg", poses); }, dir / "bad.reg", "",
                      "a scan file name must be non-empty, on one line");
  EXPECT_FALSE(std::filesystem::exists(dir / "bad.reg"));
}

}  // namespace
}  // namespace mapstation
