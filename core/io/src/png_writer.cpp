#include "mapstation/io/png_writer.hpp"

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <string>

#include "mapstation/io/atomic_file.hpp"
#include "mapstation/io/error.hpp"

namespace mapstation::io {

std::string encodePng(const std::filesystem::path& file, int width, int height, int channels,
                      const std::vector<std::uint8_t>& pixels, ChannelOrder order) {
  if (channels != 1 && channels != 3 && channels != 4) {
    fail(file, "a PNG has 1, 3 or 4 channels, not " + std::to_string(channels));
  }
  if (width <= 0 || height <= 0 ||
      pixels.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * channels) {
    fail(file, "image size does not match its pixels");
  }
  // OpenCV's encoder expects BGR(A): RGB pixels get red and blue swapped on the copy.
  cv::Mat image(height, width, CV_8UC(channels));
  const bool swap = order == ChannelOrder::Rgb;
  const std::size_t row_bytes = static_cast<std::size_t>(width) * channels;
  for (int y = 0; y < height; ++y) {
    const std::uint8_t* src = pixels.data() + static_cast<std::size_t>(y) * row_bytes;
    std::uint8_t* dst = image.ptr<std::uint8_t>(y);
    for (std::size_t i = 0; i < row_bytes; i += static_cast<std::size_t>(channels)) {
      if (channels == 1 || !swap) {
        for (int c = 0; c < channels; ++c) dst[i + c] = src[i + c];
        continue;
      }
      dst[i] = src[i + 2];
      dst[i + 1] = src[i + 1];
      dst[i + 2] = src[i];
      if (channels == 4) dst[i + 3] = src[i + 3];
    }
  }
  std::vector<std::uint8_t> png;
  bool encoded = false;
  try {
    encoded = cv::imencode(".png", image, png);
  } catch (const cv::Exception& e) {
    fail(file, std::string("could not encode the picture as PNG: ") + e.what());
  }
  if (!encoded) fail(file, "could not encode the picture as PNG");
  return std::string(png.begin(), png.end());
}

void writePng(const std::filesystem::path& file, int width, int height, int channels,
              const std::vector<std::uint8_t>& pixels, ChannelOrder order) {
  writeFileAtomically(file, encodePng(file, width, height, channels, pixels, order));
}

}  // namespace mapstation::io
