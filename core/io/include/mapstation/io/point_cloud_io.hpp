#pragma once
// Reading and writing scans by file extension: .pcd, .ply, .las, .laz (LASzip-compressed LAS),
// .bin (KITTI float32 x y z intensity), all decoded by our own code; PCL only writes PCD (kept
// out of this header).
#include <Eigen/Geometry>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "mapstation/geometry/point_cloud.hpp"
#include "mapstation/io/error.hpp"
#include "mapstation/io/kitti_bin.hpp"

namespace mapstation::io {

enum class CloudFormat { Pcd, Ply, Las, Laz, KittiBin };

// From the extension (case-insensitive). Fails with the list of supported extensions for
// anything else.
CloudFormat cloudFormatFromPath(const std::filesystem::path& file);
const char* cloudFormatName(CloudFormat format);

// What the extension cannot tell.
struct CloudReadOptions {
  // `.bin` files have no header: 16-byte x y z intensity records (KITTI) unless told otherwise.
  KittiBinLayout kitti_layout = KittiBinLayout::XyzIntensity;
};

// Points with NaN/Inf coordinates are dropped and counted in `report` (with a warning).
// PCD/PLY: x, y, z (any numeric type); intensity from a field named intensity, i,
// scalar_intensity or reflectivity; per-point time from time, t, timestamp or offset_time (any
// numeric type, values as stored). Colour is read from LAS only.
geometry::PointCloud readPointCloud(const std::filesystem::path& file, ReadReport* report = nullptr);
geometry::PointCloud readPointCloud(const std::filesystem::path& file, const CloudReadOptions& options,
                                    ReadReport* report = nullptr);

// Drops points with a NaN/Inf coordinate; adds the count to `report` with the warning
// "dropped N points with NaN/Inf coordinates". Returns the count. Every reader uses it.
std::size_t dropNonFinitePoints(geometry::PointCloud& cloud, ReadReport* report);

enum class PcdEncoding { Ascii, Binary, BinaryCompressed };

struct CloudWriteOptions {
  PcdEncoding pcd_encoding = PcdEncoding::Binary;
  bool ply_binary = true;  // binary little-endian; false writes ASCII
  // PCD/PLY store x y z as float32 (what every tool expects). Georeferenced clouds with
  // coordinates beyond ~10^4 m lose millimetres in float32: set this to store float64.
  bool pcd_ply_double_coordinates = false;
  // KITTI .bin layout.
  KittiBinLayout kitti_layout = KittiBinLayout::XyzIntensity;
  // LAS and LAZ: version 1.minor (2, 3 or 4) and point data format (0-3 or 6-8). Formats
  // without gps_time (0, 2) drop per-point time; formats without RGB drop colour.
  int las_version_minor = 2;
  int las_point_format = 1;
  // LAS stores integers: coordinate = offset + scale * integer. Scale 1 mm by default; the
  // offset defaults to the cloud's minimum corner rounded to metres.
  double las_scale = 0.001;
  // LAZ: points per chunk (chunks are compressed independently, on all cores).
  std::uint32_t laz_chunk_size = 50000;
};

// Writes through a temporary file renamed into place, so a failed write leaves the old file.
void writePointCloud(const std::filesystem::path& file, const geometry::PointCloud& cloud,
                     const CloudWriteOptions& options = {});

// What `mapstation info` prints about a cloud file. Reading it reads the whole cloud (bounds and
// the non-finite count need every point).
struct CloudFileInfo {
  std::filesystem::path file;
  CloudFormat format = CloudFormat::Pcd;
  std::string encoding;              // e.g. "PCD 0.7 binary_compressed", "LAS 1.4 point format 7",
                                     // "LAZ 1.2 point format 3 (34 B/point), 3 chunks"
  std::vector<std::string> fields;   // as named in the file
  std::uint64_t file_bytes = 0;
  std::size_t point_count = 0;       // points kept (finite)
  std::size_t dropped_non_finite = 0;
  Eigen::AlignedBox3d bounds;        // empty box for an empty cloud
  bool has_intensity = false, has_rgb = false;
  std::optional<double> time_min, time_max;  // present when the file has per-point time
  std::vector<std::string> warnings;         // read warnings, plus "the file holds no points"

  bool empty() const { return point_count == 0; }
  // Several "key: value" lines, one fact each, for the terminal.
  std::string summary() const;
};

CloudFileInfo describePointCloud(const std::filesystem::path& file, const CloudReadOptions& options = {});

}  // namespace mapstation::io
