#include "mapstation/io/grid_map_io.hpp"

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "image_header.hpp"
#include "mapstation/io/atomic_file.hpp"
#include "mapstation/io/text_reader.hpp"

namespace mapstation::io {
namespace {

// The YAML files of map_server are flat `key: value` maps; origin is a flow list [x, y, yaw].
// A full YAML library would accept far more than map_server does, so we parse just that.
std::vector<double> parseFlowList(const TextReader& reader, std::string_view value, const char* key) {
  value = trim(value);
  if (value.size() < 2 || value.front() != '[' || value.back() != ']') {
    reader.fail(std::string(key) + ": expected a list like [x, y, yaw]");
  }
  std::vector<double> out;
  for (const auto token : splitFields(value.substr(1, value.size() - 2), ',')) {
    out.push_back(reader.toDouble(token, key));
  }
  return out;
}

std::string_view stripComment(std::string_view line) {
  const std::size_t hash = line.find('#');
  return hash == std::string_view::npos ? line : line.substr(0, hash);
}

std::string unquote(std::string_view v) {
  v = trim(v);
  if (v.size() >= 2 && (v.front() == '"' || v.front() == '\'') && v.back() == v.front()) {
    v = v.substr(1, v.size() - 2);
  }
  return std::string(v);
}

// map_server's default free_thresh: just below the occupancy of the unknown gray 205 (0.19608).
constexpr double kDefaultFreeThresh = 0.196;

double pixelOccupancy(double gray, bool negate) { return negate ? gray / 255.0 : (255.0 - gray) / 255.0; }

}  // namespace

bool unknownGrayCountsAsFree(const GridMapYaml& yaml) {
  return yaml.mode != "raw" && pixelOccupancy(205.0, yaml.negate) < yaml.free_thresh;
}

GridMapYaml readGridMapYaml(const std::filesystem::path& yaml_file) {
  TextReader reader(yaml_file);
  GridMapYaml y;
  bool has_image = false, has_resolution = false, has_origin = false;
  std::string line;
  while (reader.next(line)) {
    const std::string_view content = trim(stripComment(line));
    if (content.empty()) continue;
    const std::size_t colon = content.find(':');
    if (colon == std::string_view::npos) reader.fail("expected 'key: value'");
    const std::string key(trim(content.substr(0, colon)));
    const std::string_view value = trim(content.substr(colon + 1));
    if (key == "image") {
      y.image = unquote(value);
      if (y.image.empty()) reader.fail("image: empty file name");
      has_image = true;
    } else if (key == "resolution") {
      y.resolution = reader.toDouble(value, "resolution");
      if (!(y.resolution > 0.0)) reader.fail("resolution must be positive");
      has_resolution = true;
    } else if (key == "origin") {
      const auto o = parseFlowList(reader, value, "origin");
      if (o.size() != 3) reader.fail("origin: expected 3 numbers [x, y, yaw], got " + std::to_string(o.size()));
      y.origin_x = o[0];
      y.origin_y = o[1];
      y.origin_yaw = o[2];
      has_origin = true;
    } else if (key == "negate") {
      const std::string v = unquote(value);
      if (v == "0" || v == "false") y.negate = false;
      else if (v == "1" || v == "true") y.negate = true;
      else reader.fail("negate: expected 0 or 1, got '" + v + "'");
    } else if (key == "occupied_thresh") {
      y.occupied_thresh = reader.toDouble(value, "occupied_thresh");
    } else if (key == "free_thresh") {
      y.free_thresh = reader.toDouble(value, "free_thresh");
    } else if (key == "mode") {
      y.mode = unquote(value);
      if (y.mode != "trinary" && y.mode != "scale" && y.mode != "raw") {
        reader.fail("mode: expected trinary, scale or raw, got '" + y.mode + "'");
      }
    }
    // Other keys (e.g. comments turned into keys by some tools) are ignored, as map_server does.
  }
  if (!has_image) fail(yaml_file, "missing required key 'image'");
  if (!has_resolution) fail(yaml_file, "missing required key 'resolution'");
  if (!has_origin) fail(yaml_file, "missing required key 'origin'");
  if (y.occupied_thresh < 0 || y.occupied_thresh > 1 || y.free_thresh < 0 || y.free_thresh > 1) {
    fail(yaml_file, "occupied_thresh and free_thresh must lie in [0, 1]");
  }
  if (y.free_thresh > y.occupied_thresh) fail(yaml_file, "free_thresh is larger than occupied_thresh");
  return y;
}

geometry::OccupancyGrid readGridMap(const std::filesystem::path& yaml_file, ReadReport* report,
                                    const GridLoadOptions& options) {
  const GridMapYaml y = readGridMapYaml(yaml_file);
  std::filesystem::path image_path = y.image;
  if (image_path.is_relative()) image_path = yaml_file.parent_path() / image_path;
  detail::checkGridImageHeader(image_path);  // sizes checked before OpenCV allocates anything
  cv::Mat image;
  try {
    image = cv::imread(image_path.string(), cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {  // OpenCV's own limits and decoder failures
    fail(image_path, "cannot decode the image: " + e.msg);
  }
  if (image.empty()) fail(image_path, "cannot decode the image (expected PGM or PNG)");
  if (image.depth() != CV_8U) fail(image_path, "only 8-bit images are supported");
  const int channels = image.channels();
  // Alpha is ignored, as map_server does: average the colour channels only.
  const int colour_channels = (channels == 2 || channels == 4) ? channels - 1 : channels;

  geometry::OccupancyGrid grid(image.cols, image.rows, y.resolution);
  grid.origin_x = y.origin_x;
  grid.origin_y = y.origin_y;
  grid.origin_yaw = y.origin_yaw;
  const bool warn_gray = unknownGrayCountsAsFree(y);
  const double free_thresh = options.gray205_as_unknown ? std::min(y.free_thresh, kDefaultFreeThresh) : y.free_thresh;
  const bool raw_mode = y.mode == "raw";
  for (int row = 0; row < image.rows; ++row) {
    const std::uint8_t* px = image.ptr<std::uint8_t>(row);
    const int gy = image.rows - 1 - row;  // image rows run down, grid rows run up
    for (int col = 0; col < image.cols; ++col) {
      int sum = 0;
      for (int c = 0; c < colour_channels; ++c) sum += px[col * channels + c];
      const double gray = static_cast<double>(sum) / colour_channels;
      geometry::Occupancy value;
      if (raw_mode) {
        value = gray <= 0.0 ? geometry::Occupancy::Free
                : gray >= 100.0 ? geometry::Occupancy::Occupied : geometry::Occupancy::Unknown;
      } else {
        const double p = pixelOccupancy(gray, y.negate);
        value = p > y.occupied_thresh ? geometry::Occupancy::Occupied
                : p < free_thresh ? geometry::Occupancy::Free : geometry::Occupancy::Unknown;
      }
      grid.at(col, gy) = value;
    }
  }
  if (report && warn_gray) {
    std::ostringstream w;
    w << yaml_file.string() << ": free_thresh " << y.free_thresh
      << " makes the usual unknown gray (205) count as free"
      << (options.gray205_as_unknown ? "; loaded it as unknown as requested"
                                     : "; load with gray205_as_unknown to treat it as unknown");
    report->warn(w.str());
  }
  return grid;
}

std::vector<GridMapFile> gridMapFiles(const std::filesystem::path& yaml_file, const geometry::OccupancyGrid& grid) {
  if (grid.width <= 0 || grid.height <= 0 || grid.cells.size() != static_cast<std::size_t>(grid.width) * grid.height) {
    fail(yaml_file, "cannot write an empty or inconsistent grid");
  }
  const std::filesystem::path image_name = yaml_file.stem().string() + ".pgm";
  std::string pgm = "P5\n" + std::to_string(grid.width) + " " + std::to_string(grid.height) + "\n255\n";
  const std::size_t header = pgm.size();
  pgm.resize(header + grid.cells.size());
  for (int gy = 0; gy < grid.height; ++gy) {
    const int row = grid.height - 1 - gy;
    for (int x = 0; x < grid.width; ++x) {
      const auto v = grid.at(x, gy);
      pgm[header + static_cast<std::size_t>(row) * grid.width + x] = static_cast<char>(
          v == geometry::Occupancy::Occupied ? 0 : v == geometry::Occupancy::Free ? 254 : 205);
    }
  }
  std::ostringstream yaml;
  yaml << std::setprecision(17) << "image: " << image_name.string() << "\nresolution: " << grid.resolution
       << "\norigin: [" << grid.origin_x << ", " << grid.origin_y << ", " << grid.origin_yaw
       << "]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\nmode: trinary\n";
  return {{yaml_file.parent_path() / image_name, std::move(pgm)}, {yaml_file, yaml.str()}};
}

void writeGridMap(const std::filesystem::path& yaml_file, const geometry::OccupancyGrid& grid) {
  // The image first: a YAML naming an image that is not written yet must never exist.
  for (const GridMapFile& f : gridMapFiles(yaml_file, grid)) writeFileAtomically(f.path, f.bytes);
}

}  // namespace mapstation::io
