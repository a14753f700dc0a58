#pragma once
// PNG files of rendered frames: the GUI's RGBA8 framebuffer reads handed to io::writePng.
#include <cstdint>
#include <filesystem>
#include <vector>

namespace mapstation::gui {

// RGBA8, top row first. Throws io::IoError naming the file when it cannot be written.
void writePng(const std::filesystem::path& file, int width, int height, const std::vector<std::uint8_t>& rgba);

}  // namespace mapstation::gui
