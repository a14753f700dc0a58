#include <gtest/gtest.h>

#include <fstream>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "mapstation/io/error.hpp"
#include "mapstation/mapping/nogo_mask.hpp"
#include "test_data.hpp"

namespace mm = mapstation::mapping;

TEST(NoGoMask, PathSitsBesideTheYaml) {
  EXPECT_EQ(mm::noGoMaskPathFor("/a/b/map_3.yaml"), std::filesystem::path("/a/b/map_3.nogo.png"));
  EXPECT_EQ(mm::noGoMaskPathFor("office.yaml"), std::filesystem::path("office.nogo.png"));
}

TEST(NoGoMask, IsNoGoIsFalseOutside) {
  mm::NoGoMask mask(3, 2);
  mask.nogo[1 * 3 + 2] = 1;
  EXPECT_TRUE(mask.isNoGo(2, 1));
  EXPECT_FALSE(mask.isNoGo(0, 0));
  EXPECT_FALSE(mask.isNoGo(-1, 0));
  EXPECT_FALSE(mask.isNoGo(3, 1));
  EXPECT_EQ(mask.count(), 1u);
}

TEST(NoGoMask, MissingFileIsNullopt) {
  const auto dir = mapstation::test::freshTempDir("nogo_missing");
  EXPECT_FALSE(mm::readNoGoMaskFor(dir / "map.yaml", 4, 4).has_value());
}

TEST(NoGoMask, RoundTripKeepsRowOrder) {
  const auto dir = mapstation::test::freshTempDir("nogo_roundtrip");
  mm::NoGoMask mask(5, 3);
  mask.nogo[0] = 1;              // bottom-left
  mask.nogo[2 * 5 + 4] = 1;      // top-right
  mask.nogo[1 * 5 + 2] = 1;
  mm::writeNoGoMaskFor(dir / "map.yaml", mask);
  ASSERT_TRUE(std::filesystem::exists(dir / "map.nogo.png"));
  EXPECT_FALSE(std::filesystem::exists(dir / "map.nogo.png.tmp"));
  const auto back = mm::readNoGoMaskFor(dir / "map.yaml", 5, 3);
  ASSERT_TRUE(back.has_value());
  EXPECT_EQ(back->nogo, mask.nogo);
}

TEST(NoGoMask, ImageTopRowIsGridTopRow) {
  // Decode the PNG independently of readNoGoMaskFor: the image's first row is the grid's top
  // row, 0 = no-go, 255 = allowed.
  const auto dir = mapstation::test::freshTempDir("nogo_order");
  mm::NoGoMask mask(2, 3);
  mask.nogo = {1, 0,   // row 0 (bottom)
               0, 0,
               0, 1};  // row 2 (top)
  mm::writeNoGoMaskFor(dir / "m.yaml", mask);
  const cv::Mat image = cv::imread((dir / "m.nogo.png").string(), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(image.type(), CV_8UC1);
  ASSERT_EQ(image.rows, 3);
  ASSERT_EQ(image.cols, 2);
  EXPECT_EQ(image.at<std::uint8_t>(0, 0), 255);
  EXPECT_EQ(image.at<std::uint8_t>(0, 1), 0);    // top-right no-go
  EXPECT_EQ(image.at<std::uint8_t>(2, 0), 0);    // bottom-left no-go
  EXPECT_EQ(image.at<std::uint8_t>(2, 1), 255);
}

TEST(NoGoMask, HandEditedColourImageIsThresholded) {
  // An operator's touch-up in an image editor: RGB, antialiased edges (grays).
  const auto dir = mapstation::test::freshTempDir("nogo_edited");
  cv::Mat image(1, 4, CV_8UC3);
  image.at<cv::Vec3b>(0, 0) = {0, 0, 0};
  image.at<cv::Vec3b>(0, 1) = {100, 100, 100};
  image.at<cv::Vec3b>(0, 2) = {200, 200, 200};
  image.at<cv::Vec3b>(0, 3) = {255, 255, 255};
  ASSERT_TRUE(cv::imwrite((dir / "m.nogo.png").string(), image));
  const auto mask = mm::readNoGoMaskFor(dir / "m.yaml", 4, 1);
  ASSERT_TRUE(mask.has_value());
  EXPECT_EQ(mask->nogo, (std::vector<std::uint8_t>{1, 1, 0, 0}));
}

TEST(NoGoMask, SizeMismatchNamesFileAndSizes) {
  const auto dir = mapstation::test::freshTempDir("nogo_size");
  mm::writeNoGoMaskFor(dir / "map.yaml", mm::NoGoMask(4, 3));
  try {
    mm::readNoGoMaskFor(dir / "map.yaml", 5, 3);
    FAIL() << "expected IoError";
  } catch (const mapstation::io::IoError& e) {
    EXPECT_NE(std::string(e.what()).find("map.nogo.png"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("4 x 3"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("5 x 3"), std::string::npos) << e.what();
  }
}

TEST(NoGoMask, GarbageFileIsAnIoError) {
  const auto dir = mapstation::test::freshTempDir("nogo_garbage");
  std::ofstream(dir / "map.nogo.png") << "this is not a png";
  EXPECT_THROW(mm::readNoGoMaskFor(dir / "map.yaml", 2, 2), mapstation::io::IoError);
  std::ofstream(dir / "empty.nogo.png");
  EXPECT_THROW(mm::readNoGoMaskFor(dir / "empty.yaml", 2, 2), mapstation::io::IoError);
}

TEST(NoGoMask, InconsistentMaskIsNotWritten) {
  const auto dir = mapstation::test::freshTempDir("nogo_bad_write");
  mm::NoGoMask mask(3, 3);
  mask.nogo.resize(4);
  EXPECT_THROW(mm::writeNoGoMaskFor(dir / "map.yaml", mask), mapstation::io::IoError);
  EXPECT_FALSE(std::filesystem::exists(dir / "map.nogo.png"));
}
