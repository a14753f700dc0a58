#include "mapstation/io/nogo_mask_io.hpp"

#include <algorithm>
#include <string>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "mapstation/io/atomic_file.hpp"
#include "mapstation/io/error.hpp"
#include "mapstation/io/png_writer.hpp"

namespace mapstation::io {

bool NoGoMask::isNoGo(int col, int row) const {
  return inside(col, row) && nogo[static_cast<std::size_t>(row) * width + col] != 0;
}

std::size_t NoGoMask::count() const {
  return static_cast<std::size_t>(std::count_if(nogo.begin(), nogo.end(), [](std::uint8_t v) { return v != 0; }));
}

std::filesystem::path noGoMaskPathFor(const std::filesystem::path& yaml) {
  return yaml.parent_path() / (yaml.stem().string() + ".nogo.png");
}

std::optional<NoGoMask> readNoGoMaskFor(const std::filesystem::path& yaml, int width, int height) {
  const std::filesystem::path file = noGoMaskPathFor(yaml);
  std::error_code ec;
  if (!std::filesystem::exists(file, ec)) return std::nullopt;
  // Decode from memory so a missing/unreadable file is reported by our reader, not silently
  // turned into an empty cv::Mat.
  const std::string bytes = readWholeFile(file);
  const cv::Mat encoded(1, static_cast<int>(bytes.size()), CV_8UC1, const_cast<char*>(bytes.data()));
  const cv::Mat image = bytes.empty() ? cv::Mat() : cv::imdecode(encoded, cv::IMREAD_GRAYSCALE);
  if (image.empty()) fail(file, "not a readable PNG image (no-go mask)");
  if (image.depth() != CV_8U) fail(file, "no-go mask must be an 8-bit image");
  if (image.cols != width || image.rows != height) {
    fail(file, "no-go mask is " + std::to_string(image.cols) + " x " + std::to_string(image.rows) +
                       " pixels but the map is " + std::to_string(width) + " x " + std::to_string(height));
  }
  NoGoMask mask(width, height);
  for (int r = 0; r < height; ++r) {
    const std::uint8_t* src = image.ptr<std::uint8_t>(height - 1 - r);  // image top row = grid top row
    std::uint8_t* dst = mask.nogo.data() + static_cast<std::size_t>(r) * width;
    for (int c = 0; c < width; ++c) dst[c] = src[c] < 128 ? 1 : 0;
  }
  return mask;
}

std::string encodeNoGoMask(const NoGoMask& mask, const std::filesystem::path& file) {
  if (mask.width <= 0 || mask.height <= 0 ||
      mask.nogo.size() != static_cast<std::size_t>(mask.width) * mask.height) {
    fail(file, "cannot write an empty or inconsistent no-go mask");
  }
  std::vector<std::uint8_t> image(mask.nogo.size());  // grey, top row first: image top row = grid top row
  for (int r = 0; r < mask.height; ++r) {
    const std::uint8_t* src = mask.nogo.data() + static_cast<std::size_t>(r) * mask.width;
    std::uint8_t* dst = image.data() + static_cast<std::size_t>(mask.height - 1 - r) * mask.width;
    for (int c = 0; c < mask.width; ++c) dst[c] = src[c] ? 0 : 255;
  }
  return encodePng(file, mask.width, mask.height, 1, image);
}

void writeNoGoMaskFor(const std::filesystem::path& yaml, const NoGoMask& mask) {
  const std::filesystem::path file = noGoMaskPathFor(yaml);
  writeFileAtomically(file, encodeNoGoMask(mask, file));
}

}  // namespace mapstation::io
