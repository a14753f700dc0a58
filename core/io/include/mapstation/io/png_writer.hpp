#pragma once
// The one PNG writer: screenshots, grid pictures, no-go masks and plan images all go through it.
// 8 bits per channel, rows top first; the file is replaced atomically (atomic_file.hpp), so a
// failed write never leaves half a PNG or harms the previous file.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace mapstation::io {

// How the colour channels of a pixel are laid out: Rgb (RGB / RGBA, the GL framebuffer's order)
// or Bgr (BGR / BGRA, OpenCV's, for pictures drawn with cv::line and friends).
enum class ChannelOrder { Rgb, Bgr };

// `channels`: 1 (grey), 3 (colour) or 4 (colour + alpha); pixels.size() == width * height *
// channels. Throws IoError naming the file when the sizes do not match or the file cannot be
// written.
void writePng(const std::filesystem::path& file, int width, int height, int channels,
              const std::vector<std::uint8_t>& pixels, ChannelOrder order = ChannelOrder::Rgb);
// The PNG file's bytes, for a save that stages several files before renaming any (the session's
// grid parts); `file` only names the picture in errors.
std::string encodePng(const std::filesystem::path& file, int width, int height, int channels,
                      const std::vector<std::uint8_t>& pixels, ChannelOrder order = ChannelOrder::Rgb);

}  // namespace mapstation::io
