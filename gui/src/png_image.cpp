#include "mapstation/gui/png_image.hpp"

#include "mapstation/io/png_writer.hpp"

namespace mapstation::gui {

void writePng(const std::filesystem::path& file, int width, int height, const std::vector<std::uint8_t>& rgba) {
  io::writePng(file, width, height, 4, rgba);
}

}  // namespace mapstation::gui
