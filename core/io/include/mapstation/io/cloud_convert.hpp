#pragma once
// Converting a point file from one format to another (what `mapstation convert IN OUT` does):
// any cloud readPointCloud reads to any writePointCloud writes, keeping coordinates and the
// optional fields (intensity, per-point / GPS time, colour) that both the input and the output
// format hold. Values are kept as stored: LAS gps_time stays absolute, PCD/PLY times stay offsets.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "mapstation/io/point_cloud_io.hpp"

namespace mapstation::io {

struct ConvertOptions {
  CloudReadOptions read;    // the KITTI .bin layout of the input
  CloudWriteOptions write;  // encodings, LAS version and scale, KITTI layout of the output
  // LAS/LAZ point format: unset picks the smallest that keeps the input's fields (0 plain, 1 with
  // GPS time, 2 with colour, 3 with both; with LAS 1.4: 6, or 7 with colour), so nothing is
  // dropped unless asked for. `write.las_point_format` is ignored (this one wins).
  std::optional<int> las_point_format;
  // Replace an existing OUT (without it an existing OUT is refused, untouched). IN and OUT being
  // the same file is refused always.
  bool force = false;

  std::string validate() const;  // "" when usable (LAS version / point format / scale)
};

struct ConvertResult {
  std::filesystem::path input, output;
  CloudFormat input_format = CloudFormat::Pcd, output_format = CloudFormat::Pcd;
  std::string output_encoding;          // e.g. "LAS 1.2 point format 3", "PCD binary"
  std::size_t points = 0;
  std::size_t dropped_non_finite = 0;   // NaN/Inf points of the input (not written)
  std::vector<std::string> kept;        // "xyz", "intensity", "time", "rgb"
  std::vector<std::string> dropped;     // fields of the input that the output format cannot hold
  std::vector<std::string> warnings;    // read warnings, values changed to fit (e.g. rounding)

  // One line: "3 points LAS -> PLY binary: kept xyz, intensity, time; dropped rgb (not in PLY binary)".
  std::string summary() const;
};

// Refuses (IoError, nothing written) an OUT that exists without options.force, and an OUT that is
// the same file as IN (std::filesystem::equivalent) even with it.
// The output is written through a temporary file renamed into place, so a failure (unreadable or
// truncated input, unknown extension, bad options) leaves an existing OUT untouched and creates
// none. Fails with IoError naming the file and the problem; std::invalid_argument for options
// that do not validate().
ConvertResult convertPointCloud(const std::filesystem::path& input, const std::filesystem::path& output,
                                const ConvertOptions& options = {});

}  // namespace mapstation::io
