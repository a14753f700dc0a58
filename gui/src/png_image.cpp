#include "mapstation/gui/png_image.hpp"

#include <stb/stb_image_write.h>

#include "mapstation/io/error.hpp"

namespace mapstation::gui {

void writePng(const std::filesystem::path& file, int width, int height, const std::vector<std::uint8_t>& rgba) {
  if (width <= 0 || height <= 0 || rgba.size() != static_cast<std::size_t>(width) * height * 4) {
    throw io::IoError(file, "", "image size does not match its pixels");
  }
  // Written beside the target and renamed, so a failed write never leaves half a PNG.
  const std::filesystem::path tmp = file.string() + ".tmp";
  if (!stbi_write_png(tmp.string().c_str(), width, height, 4, rgba.data(), width * 4)) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw io::IoError(file, "", "cannot write the PNG (is the folder there and writable?)");
  }
  std::error_code ec;
  std::filesystem::rename(tmp, file, ec);
  if (ec) throw io::IoError(file, "", "cannot rename the PNG into place: " + ec.message());
}

}  // namespace mapstation::gui
