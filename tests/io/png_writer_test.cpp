// io::writePng, the one PNG writer: pixels and channel order survive a round trip through an
// independent decoder (OpenCV's), bad sizes are refused naming the file, and a failed write leaves
// the previous file as it was.
#include "mapstation/io/png_writer.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "mapstation/io/error.hpp"
#include "test_data.hpp"

namespace {

using mapstation::io::IoError;
using mapstation::io::writePng;

std::vector<std::uint8_t> pattern(int width, int height, int channels) {
  std::vector<std::uint8_t> pixels(static_cast<std::size_t>(width) * height * channels);
  for (std::size_t i = 0; i < pixels.size(); ++i) pixels[i] = static_cast<std::uint8_t>((i * 37 + i / 7) % 256);
  return pixels;
}

// The file decoded by OpenCV, back in RGB(A) / grey order, top row first.
std::vector<std::uint8_t> decode(const std::filesystem::path& file, int& width, int& height, int& channels) {
  const cv::Mat image = cv::imread(file.string(), cv::IMREAD_UNCHANGED);
  width = image.cols;
  height = image.rows;
  channels = image.channels();
  std::vector<std::uint8_t> out;
  for (int y = 0; y < image.rows; ++y) {
    const std::uint8_t* row = image.ptr<std::uint8_t>(y);
    for (int x = 0; x < image.cols; ++x) {
      const std::uint8_t* p = row + x * channels;
      if (channels == 1) {
        out.push_back(p[0]);
        continue;
      }
      out.push_back(p[2]);
      out.push_back(p[1]);
      out.push_back(p[0]);
      if (channels == 4) out.push_back(p[3]);
    }
  }
  return out;
}

std::string contents(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(PngWriter, GreyRgbAndRgbaRoundTrip) {
  const auto dir = mapstation::test::freshTempDir("png_writer_round_trip");
  for (int channels : {1, 3, 4}) {
    const auto file = dir / ("image" + std::to_string(channels) + ".png");
    const auto pixels = pattern(13, 7, channels);
    writePng(file, 13, 7, channels, pixels);
    int w = 0, h = 0, c = 0;
    const auto back = decode(file, w, h, c);
    EXPECT_EQ(w, 13);
    EXPECT_EQ(h, 7);
    EXPECT_EQ(c, channels);
    EXPECT_EQ(back, pixels) << channels << " channels";
    EXPECT_FALSE(std::filesystem::exists(file.string() + ".tmp"));
  }
}

TEST(PngWriter, RedStaysRed) {
  const auto file = mapstation::test::freshTempDir("png_writer_red") / "red.png";
  writePng(file, 1, 1, 3, {255, 0, 0});
  const cv::Mat image = cv::imread(file.string(), cv::IMREAD_COLOR);  // BGR
  ASSERT_EQ(image.rows, 1);
  EXPECT_EQ(image.at<cv::Vec3b>(0, 0), cv::Vec3b(0, 0, 255));
}

TEST(PngWriter, BgrPixelsAreWrittenAsTheirColours) {
  const auto dir = mapstation::test::freshTempDir("png_writer_bgr");
  writePng(dir / "bgr.png", 2, 1, 3, {255, 0, 0, 0, 10, 200}, mapstation::io::ChannelOrder::Bgr);
  writePng(dir / "rgb.png", 2, 1, 3, {0, 0, 255, 200, 10, 0});
  EXPECT_EQ(contents(dir / "bgr.png"), contents(dir / "rgb.png"));
  int w = 0, h = 0, c = 0;
  EXPECT_EQ(decode(dir / "bgr.png", w, h, c), (std::vector<std::uint8_t>{0, 0, 255, 200, 10, 0}));
}

TEST(PngWriter, BadSizesAreRefusedAndTheOldFileKept) {
  const auto file = mapstation::test::freshTempDir("png_writer_bad") / "kept.png";
  writePng(file, 2, 2, 1, {1, 2, 3, 4});
  const std::string before = contents(file);
  const auto expectRefused = [&](int w, int h, int c, std::size_t n, const char* why) {
    try {
      writePng(file, w, h, c, std::vector<std::uint8_t>(n, 7));
      ADD_FAILURE() << "accepted " << why;
    } catch (const IoError& e) {
      EXPECT_EQ(e.file(), file.string()) << why;
    }
  };
  expectRefused(2, 2, 3, 4, "too few pixels");
  expectRefused(0, 2, 1, 0, "zero width");
  expectRefused(2, -1, 1, 0, "negative height");
  expectRefused(2, 2, 2, 8, "two channels");
  EXPECT_EQ(contents(file), before);
}

TEST(PngWriter, AMissingFolderIsAClearError) {
  const auto file = mapstation::test::freshTempDir("png_writer_missing") / "no" / "such" / "dir" / "x.png";
  EXPECT_THROW(writePng(file, 1, 1, 1, {0}), IoError);
  EXPECT_FALSE(std::filesystem::exists(file));
}

}  // namespace
