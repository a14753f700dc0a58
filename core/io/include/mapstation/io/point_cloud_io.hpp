#pragma once
// Reading and writing scans by file extension: .pcd, .ply (via PCL, kept out of this header),
// .las (our own reader/writer), .bin (KITTI float32 x y z intensity). .laz is refused clearly.
#include <filesystem>

#include "mapstation/geometry/point_cloud.hpp"
#include "mapstation/io/error.hpp"

namespace mapstation::io {

enum class CloudFormat { Pcd, Ply, Las, KittiBin };

// From the extension (case-insensitive). Fails with "LAZ (compressed LAS) is not supported yet;
// convert it to LAS" for .laz and with the list of supported extensions for anything else.
CloudFormat cloudFormatFromPath(const std::filesystem::path& file);
const char* cloudFormatName(CloudFormat format);

// Points with NaN/Inf coordinates are dropped and counted in `report` (with a warning).
geometry::PointCloud readPointCloud(const std::filesystem::path& file, ReadReport* report = nullptr);

enum class PcdEncoding { Ascii, Binary, BinaryCompressed };

struct CloudWriteOptions {
  PcdEncoding pcd_encoding = PcdEncoding::Binary;
  bool ply_binary = true;
  // LAS: version 1.minor (2, 3 or 4) and point data format (0-3 or 6-8). Formats without
  // gps_time (0, 2) drop per-point time; formats without RGB drop colour.
  int las_version_minor = 2;
  int las_point_format = 1;
  // LAS stores integers: coordinate = offset + scale * integer. Scale 1 mm by default; the
  // offset defaults to the cloud's minimum corner rounded to metres.
  double las_scale = 0.001;
};

// Writes through a temporary file renamed into place, so a failed write leaves the old file.
void writePointCloud(const std::filesystem::path& file, const geometry::PointCloud& cloud,
                     const CloudWriteOptions& options = {});

}  // namespace mapstation::io
