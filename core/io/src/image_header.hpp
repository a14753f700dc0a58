#pragma once
// Grid-map images are checked before OpenCV decodes them: OpenCV allocates the whole image from
// the header's width and height (up to 2^30 pixels) before it finds out the data is missing, and
// reports its own limit with an exception of its own. Reading the few header bytes of PGM/PPM and
// PNG ourselves turns both into one IoError naming the image and the sizes.
#include <cstdint>
#include <filesystem>

namespace mapstation::io::detail {

// Pixels a grid map may have: 2^28 (16384 × 16384, e.g. 820 m × 820 m at 5 cm). The grid takes
// one byte a cell and the decoded image up to four more.
constexpr std::uint64_t kMaxGridImagePixels = std::uint64_t(1) << 28;

// Fails (IoError naming `image`) when a PBM/PGM/PPM (P1-P6) or PNG header is malformed,
// claims zero or more than kMaxGridImagePixels pixels, or claims more pixel data than the file can
// hold (raw PGM/PPM: width × height × bytes a pixel after the header, raw PBM: a bit a pixel;
// ASCII: two bytes a value, one for PBM;
// PNG: at most 1032:1, deflate's largest ratio). Other formats are left to OpenCV.
void checkGridImageHeader(const std::filesystem::path& image);

}  // namespace mapstation::io::detail
