// The 4x4 transform text file of `mapstation register`.
#include <gtest/gtest.h>

#include <fstream>

#include "garage_scan.hpp"
#include "mapstation/io/error.hpp"
#include "mapstation/registration/transform_file.hpp"
#include "test_data.hpp"

namespace reg = mapstation::registration;

namespace {
std::filesystem::path writeText(const std::string& name, const std::string& text) {
  const auto dir = mapstation::test::freshTempDir("transform_file_" + name);
  const auto file = dir / "T.txt";
  std::ofstream(file) << text;
  return file;
}
}  // namespace

TEST(TransformFile, RoundTripsAtFullPrecision) {
  const auto T = mapstation::test::randomPose(33.0, 2.5, 8);
  const auto file = writeText("roundtrip", reg::transformText(T));
  EXPECT_LT((reg::readTransformFile(file).matrix() - T.matrix()).cwiseAbs().maxCoeff(), 1e-15);
}

TEST(TransformFile, ReadsSixDigitFilesWithComments) {
  const auto file = writeText("six", "# small_gicp style\n 0.999925 0.0121483 -0.00177009 0.488882\n"
                                     "-0.0121523 0.999924 -0.00228657 0.121214\n"
                                     "0.00174218 0.00230791 0.999996 -0.0253342\n0 0 0 1\n");
  const auto T = reg::readTransformFile(file);
  EXPECT_NEAR(T.translation().x(), 0.488882, 1e-12);
  EXPECT_LT((T.linear().transpose() * T.linear() - Eigen::Matrix3d::Identity()).norm(), 1e-12);
}

TEST(TransformFile, BadFilesNameTheProblem) {
  const auto expectError = [](const std::string& name, const std::string& text, const std::string& what) {
    const auto file = writeText(name, text);
    try {
      reg::readTransformFile(file);
      ADD_FAILURE() << name << ": no error";
    } catch (const mapstation::io::IoError& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("T.txt"), std::string::npos) << e.what();
    }
  };
  expectError("short", "1 0 0 0\n0 1 0 0\n0 0 1 0\n", "found 12");
  expectError("word", "1 0 0 0\n0 1 x 0\n0 0 1 0\n0 0 0 1\n", "'x' is not a finite number");
  expectError("row", "1 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 1 1\n", "last row");
  expectError("scaled", "2 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 0 1\n", "not a rotation");
  expectError("long", "1 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 0 1 5\n", "more than 16");
  try {
    reg::readTransformFile("/nonexistent/T.txt");
    ADD_FAILURE() << "missing file: no error";
  } catch (const mapstation::io::IoError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/T.txt"), std::string::npos);
  }
}
