#pragma once
// No-go zones: a mask layer beside the occupancy grid. The grid says what the sensors saw; the
// mask says where the operator forbids the robot to go (stairs, carpets, a desk area). Keeping
// them apart means re-flattening the map never loses the operator's zones, and a planner can
// treat no-go cells as obstacles without the map claiming there is a wall.
//
// On disk the mask is stored next to the map YAML as `<yaml stem>.nogo.png` (8-bit gray, same
// size and row order as the map image: top row first; 0 = no-go, 255 = allowed). The reader and
// writer sit here with the map's own (grid_map_io.hpp).
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace mapstation::io {

struct NoGoMask {
  int width = 0, height = 0;
  std::vector<std::uint8_t> nogo;  // 1 = no-go; row-major, row 0 = bottom like OccupancyGrid

  NoGoMask() = default;
  NoGoMask(int w, int h) : width(w), height(h), nogo(static_cast<std::size_t>(w) * h, 0) {}

  bool inside(int col, int row) const { return col >= 0 && row >= 0 && col < width && row < height; }
  // False outside the mask (an absent mask forbids nothing).
  bool isNoGo(int col, int row) const;
  std::size_t count() const;  // number of no-go cells
};

// `<yaml folder>/<yaml stem>.nogo.png`.
std::filesystem::path noGoMaskPathFor(const std::filesystem::path& yaml);

// Reads the mask stored beside `yaml`. nullopt when there is no mask file; IoError naming the
// file when it cannot be decoded or is not width x height. Colour images are converted to gray;
// a pixel darker than 128 is no-go, so a mask touched up in an image editor (antialiased
// brush edges) still reads as intended.
std::optional<NoGoMask> readNoGoMaskFor(const std::filesystem::path& yaml, int width, int height);

// The PNG bytes of the mask (for saves that stage several files before renaming any); IoError
// naming `file` for an empty or inconsistent mask.
std::string encodeNoGoMask(const NoGoMask& mask, const std::filesystem::path& file);
// Writes the mask beside `yaml` atomically (temporary file + fsync + rename).
void writeNoGoMaskFor(const std::filesystem::path& yaml, const NoGoMask& mask);

}  // namespace mapstation::io
