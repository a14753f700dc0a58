#pragma once
// ASPRS LAS 1.2 / 1.3 / 1.4, uncompressed, with our own reader and writer (no PCL, no libLAS).
// Point data record formats 0-3 (any version) and 6-8 (LAS 1.4 only) are supported; the
// waveform formats (4, 5, 9, 10) are refused. All values are little-endian.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "mapstation/geometry/point_cloud.hpp"
#include "mapstation/io/error.hpp"

namespace mapstation::io {

// The public header block, as far as MapStation uses it.
struct LasHeader {
  int version_major = 1;
  int version_minor = 2;
  int point_format = 0;             // point data record format id (0-3, 6-8 here)
  std::uint16_t record_length = 0;  // bytes of one point record; more than the format's minimum
                                    // means "extra bytes" per point, which the reader skips
  std::uint64_t point_count = 0;    // LAS 1.4: the 64-bit count (the legacy 32-bit one may be 0)
  std::uint16_t header_size = 0;
  std::uint32_t offset_to_points = 0;
  std::uint32_t vlr_count = 0;
  std::uint16_t global_encoding = 0;  // bit 0: gps_time is adjusted standard GPS time
  std::uint16_t creation_day = 0, creation_year = 0;
  Eigen::Vector3d scale = Eigen::Vector3d::Constant(0.001);
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  Eigen::Vector3d min = Eigen::Vector3d::Zero(), max = Eigen::Vector3d::Zero();
  std::string system_id, software;  // trailing NULs and blanks removed
  // Points per return number 1..15 (the legacy header has 5). All zero when writing means "every
  // point is return 1 of 1" (what writeLas stores).
  std::array<std::uint64_t, 15> points_by_return{};
  // LAZ: the point data is LASzip-compressed (the format byte had bit 7 or 6 set, which
  // `point_format` no longer has); readLas hands such files to readLaz.
  bool compressed = false;

  bool hasGpsTime() const;
  bool hasRgb() const;
};

// Bytes of a standard record of `point_format` (20, 28, 26, 34, 30, 36, 38), 0 for a format we
// do not read.
std::size_t lasStandardRecordLength(int point_format);
// Whether LAS 1.`version_minor` allows `point_format` (2, 3 need 1.2; 6-8 need 1.4) and we
// support both; otherwise returns false and sets `why` (if given).
bool lasFormatAllowed(int version_minor, int point_format, std::string* why = nullptr);

// The record's fields by name, for `mapstation info` (extra bytes appear as "extra_bytes(N)").
std::vector<std::string> lasFieldNames(const LasHeader& header);

// Reads and validates the header: signature "LASF", version, header size, offset to point data,
// VLRs inside the gap before the points, a supported point format, record length at least the
// format's, finite non-zero scale, and count × record length ≤ the bytes after the offset (for
// uncompressed files; LAZ files are checked against their chunk table by the LAZ reader).
LasHeader readLasHeader(const std::filesystem::path& file);

// Coordinates = offset + scale × stored integer; intensity; gps_time into `time` (formats
// 1, 3, 6, 7, 8); RGB (formats 2, 3, 7, 8) into `rgb`. Reports are accepted for symmetry with
// the other readers (LAS coordinates are integers, so they are always finite). A LAZ file
// (compressed point data) is read through readLaz.
geometry::PointCloud readLas(const std::filesystem::path& file, ReadReport* report = nullptr);

struct LasWriteOptions {
  int version_minor = 2;  // LAS 1.2, 1.3 or 1.4
  int point_format = 1;   // 0-3, or 6-8 with LAS 1.4
  // Stored integer = round((coordinate - offset) / scale); 1 mm keeps survey-grade precision
  // and still spans ±2,147 km around the offset.
  double scale = 0.001;
  // Empty when the options can be written, else why not.
  std::string validate() const;
};

// The offset is the cloud's minimum corner floored to whole metres, so stored integers stay
// small and positive. Intensity is rounded and clamped to 0..65535 (LAS stores uint16).
// Missing fields are written as 0 (time, colour); fields the format lacks are dropped. Fails on
// invalid options, on a NaN/Inf coordinate, and on a coordinate that does not fit in int32 at
// this scale. Written through a temporary file renamed into place.
void writeLas(const std::filesystem::path& file, const geometry::PointCloud& cloud,
              const LasWriteOptions& options = {});

}  // namespace mapstation::io
