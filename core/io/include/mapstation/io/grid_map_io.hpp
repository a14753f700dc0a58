#pragma once
// Grid maps in the ROS map_server convention: a YAML file (image, resolution, origin, negate,
// occupied_thresh, free_thresh, mode) next to a PGM/PNG image.
#include <filesystem>
#include <string>
#include <vector>

#include "mapstation/geometry/occupancy_grid.hpp"
#include "mapstation/io/error.hpp"

namespace mapstation::io {

struct GridMapYaml {
  std::string image;  // as written; relative to the YAML's folder unless absolute
  double resolution = 0.0;
  double origin_x = 0.0, origin_y = 0.0, origin_yaw = 0.0;
  bool negate = false;
  double occupied_thresh = 0.65;
  double free_thresh = 0.196;
  std::string mode = "trinary";  // trinary, scale or raw
};

// Fails naming the YAML file and line for a missing required key (image, resolution, origin),
// a malformed value, thresholds outside [0, 1] or free_thresh > occupied_thresh.
GridMapYaml readGridMapYaml(const std::filesystem::path& yaml_file);

struct GridLoadOptions {
  // map_server classifies with free_thresh; with free_thresh above 0.196 the usual unknown gray
  // (205) counts as free, which would send a robot into unmapped space. When set, a pixel counts
  // as free only when it is lighter than that gray (free_thresh capped at map_server's default
  // 0.196), so the unknown gray and everything darker is never free.
  bool gray205_as_unknown = false;
};

// Loads the image (channels averaged, alpha ignored, as map_server does) and classifies each
// pixel: p = (255 - v) / 255 (or v / 255 when negate); p > occupied_thresh -> occupied,
// p < free_thresh -> free, else unknown. `raw` mode reads v directly (0 free, 100 occupied).
// Warns (in report) when the thresholds make gray 205 count as free.
geometry::OccupancyGrid readGridMap(const std::filesystem::path& yaml_file, ReadReport* report = nullptr,
                                    const GridLoadOptions& options = {});

// The files writeGridMap writes, image first then YAML, as bytes: for saves that stage every
// file of a session before renaming any (session::saveSession).
struct GridMapFile {
  std::filesystem::path path;
  std::string bytes;
};
std::vector<GridMapFile> gridMapFiles(const std::filesystem::path& yaml_file, const geometry::OccupancyGrid& grid);

// Writes `<stem>.pgm` next to `yaml_file` (occupied 0, free 254, unknown 205) and the YAML,
// each atomically.
void writeGridMap(const std::filesystem::path& yaml_file, const geometry::OccupancyGrid& grid);

// True when a pixel of gray 205 would be classified as free under these thresholds.
bool unknownGrayCountsAsFree(const GridMapYaml& yaml);

}  // namespace mapstation::io
