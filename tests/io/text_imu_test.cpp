// IMU text formats: HDMapping CSV and the plain `t ax ay az wx wy wz` form.
#include <gtest/gtest.h>

#include <fstream>
#include <random>

#include "mapstation/io/imu_io.hpp"
#include "test_data.hpp"
#include "text_io_test_helpers.hpp"

namespace mapstation {
namespace {

geometry::ImuStream randomImuStream(std::size_t n, bool two_imus) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  geometry::ImuStream samples;
  double t = 1647090478.710633039;
  for (std::size_t i = 0; i < n; ++i) {
    geometry::ImuSample s;
    t += 0.005 + 0.001 * std::abs(unit(rng));
    s.t = t;
    s.gyro = Eigen::Vector3d(unit(rng), unit(rng), unit(rng)) * 3.0;
    s.acc = Eigen::Vector3d(unit(rng), unit(rng), 9.81 + unit(rng)) * 1.7;
    s.imu_id = two_imus ? static_cast<int>(i % 2) : 0;
    samples.push_back(s);
  }
  return samples;
}

TEST(TextImu, HdmappingCsvRoundTripKeepsFullPrecision) {
  const auto dir = test::freshTempDir("imu_csv_roundtrip");
  const auto file = dir / "imu0000.csv";
  const auto samples = randomImuStream(300, true);
  io::writeImu(file, samples, io::ImuFormat::HdmappingCsv);

  io::ImuFormat detected = io::ImuFormat::PlainWhitespace;
  const auto back = io::readImu(file, &detected);
  EXPECT_EQ(detected, io::ImuFormat::HdmappingCsv);
  ASSERT_EQ(back.size(), samples.size());
  for (std::size_t i = 0; i < samples.size(); ++i) {
    // Nanoseconds and g are the file's units: t*1e9/1e9 and a/g*g may each cost an ulp.
    EXPECT_NEAR(back[i].t, samples[i].t, test::fewUlps(samples[i].t)) << i;
    EXPECT_EQ(back[i].gyro, samples[i].gyro) << i;
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(back[i].acc[k], samples[i].acc[k], test::fewUlps(samples[i].acc[k])) << i;
    EXPECT_EQ(back[i].imu_id, samples[i].imu_id) << i;
  }
}

TEST(TextImu, PlainRoundTripIsBitExact) {
  const auto dir = test::freshTempDir("imu_plain_roundtrip");
  const auto file = dir / "imu.txt";
  const auto samples = randomImuStream(200, false);
  io::writeImu(file, samples, io::ImuFormat::PlainWhitespace);
  io::ImuFormat detected = io::ImuFormat::HdmappingCsv;
  const auto back = io::readImu(file, &detected);
  EXPECT_EQ(detected, io::ImuFormat::PlainWhitespace);
  ASSERT_EQ(back.size(), samples.size());
  for (std::size_t i = 0; i < samples.size(); ++i) {
    EXPECT_EQ(back[i].t, samples[i].t);
    EXPECT_EQ(back[i].gyro, samples[i].gyro);
    EXPECT_EQ(back[i].acc, samples[i].acc);
  }
}

TEST(TextImu, ReadsTheMandeyeBlankSeparatedLayoutByColumnName) {
  // Column order differs from the CSV header (imuId and timestampUnix last), units the same.
  const auto file = test::testDataFile("text/imu_mandeye_layout.csv");
  const auto samples = io::readImu(file);
  ASSERT_EQ(samples.size(), 3u);
  EXPECT_DOUBLE_EQ(samples[0].t, 1.0);
  EXPECT_DOUBLE_EQ(samples[2].t, 1.02);
  EXPECT_DOUBLE_EQ(samples[1].gyro.x(), 0.02);
  EXPECT_DOUBLE_EQ(samples[1].gyro.y(), -0.02);
  // 1 g in the file is standard gravity in m/s^2.
  EXPECT_DOUBLE_EQ(samples[0].acc.z(), geometry::kStandardGravity);
  EXPECT_DOUBLE_EQ(samples[1].acc.x(), 0.01 * geometry::kStandardGravity);
}

TEST(TextImu, WriterRefusesWhatTheReaderWouldReject) {
  const auto dir = test::freshTempDir("imu_write_refuse");
  auto samples = randomImuStream(5, false);
  samples[3].acc.y() = std::nan("");
  test::expectIoError([&] { io::writeImu(dir / "nan.csv", samples); }, dir / "nan.csv", "",
                      "IMU sample 3 has a non-finite value");
  EXPECT_FALSE(std::filesystem::exists(dir / "nan.csv"));

  samples = randomImuStream(5, false);
  std::swap(samples[1], samples[2]);
  test::expectIoError([&] { io::writeImu(dir / "back.txt", samples, io::ImuFormat::PlainWhitespace); },
                      dir / "back.txt", "", "IMU sample 2: timestamp goes backwards");

  samples = randomImuStream(4, true);
  test::expectIoError([&] { io::writeImu(dir / "ids.txt", samples, io::ImuFormat::PlainWhitespace); },
                      dir / "ids.txt", "", "plain form has no IMU id column");
}

TEST(TextImuBadInput, TimestampsGoingBackwardsInCsvNameTheLine) {
  const auto file = test::testDataFile("text/imu_backwards.csv");
  test::expectIoErrorAtLine([&] { io::readImu(file); }, file, 4, "timestamp goes backwards");
}

TEST(TextImuBadInput, TimestampsGoingBackwardsInPlainFormNameTheLine) {
  const auto file = test::testDataFile("text/imu_plain_backwards.txt");
  test::expectIoErrorAtLine([&] { io::readImu(file); }, file, 5, "after 10.020000000 s at line 4");
}

TEST(TextImuBadInput, WrongColumnCountNamesTheLine) {
  const auto file = test::testDataFile("text/imu_wrong_columns.csv");
  test::expectIoErrorAtLine([&] { io::readImu(file); }, file, 3, "expected 8 columns as in the header, got 7");
}

TEST(TextImuBadInput, HeaderWithoutGyroColumnsIsRefused) {
  const auto dir = test::freshTempDir("imu_bad_header");
  const auto file = dir / "imu.csv";
  std::ofstream(file) << "timestamp,timestampUnix,accX,accY,accZ\n1,0,0,0,1\n";
  test::expectIoErrorAtLine([&] { io::readImu(file); }, file, 1, "lacks the column(s) gyroX gyroY gyroZ");
}

TEST(TextImuBadInput, NonExistentFileNamesTheFile) {
  const auto file = test::testDataFile("text/no_such_imu.csv");
  test::expectIoError([&] { io::readImu(file); }, file, "", "file does not exist");
}

TEST(TextImuRealData, GtsamPointsContinuousImu) {
  MAPSTATION_SHARED_DATA_OR_SKIP(file, "lidar/gtsam_points/continuous/imu.txt");
  io::ImuFormat detected = io::ImuFormat::HdmappingCsv;
  const auto samples = io::readImu(file, &detected);
  EXPECT_EQ(detected, io::ImuFormat::PlainWhitespace);
  ASSERT_EQ(samples.size(), 23739u);  // README: 23,739 lines, 100 Hz, 237.4 s, mean |a| = 9.809
  double sum_norm = 0.0;
  for (const auto& s : samples) sum_norm += s.acc.norm();
  EXPECT_NEAR(sum_norm / samples.size(), 9.809, 0.0005);
  EXPECT_NEAR(samples.back().t - samples.front().t, 237.4, 0.05);
  EXPECT_NEAR(samples.front().t, 1647090478.710633039, 1e-6);
  EXPECT_DOUBLE_EQ(samples.front().acc.x(), -0.645305);
  EXPECT_DOUBLE_EQ(samples.front().gyro.z(), -0.020190);
}

}  // namespace
}  // namespace mapstation
