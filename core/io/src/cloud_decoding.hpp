#pragma once
// Inside io: a cloud as decoded from a file together with what `describePointCloud` reports about
// the file itself. PCD and PLY are read by our own code (pcd_header.cpp + pcd_body.cpp,
// ply_header.cpp + ply_body.cpp); the PCL-backed functions (PCD and binary PLY writing) live in
// pcl_clouds.cpp, the only PCL translation unit.
#include <array>
#include <cmath>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "mapstation/geometry/point_cloud.hpp"
#include "mapstation/io/point_cloud_io.hpp"

namespace mapstation::io::detail {

struct DecodedCloud {
  geometry::PointCloud cloud;
  std::string encoding;              // "PCD 0.7 binary", "LAS 1.4 point format 7", ...
  std::vector<std::string> fields;   // as named in the file
};

// The fields of a PCD or PLY file that become a point's intensity and time: the first of these
// names the file has, in this order of preference.
constexpr std::array<const char*, 4> kIntensityFieldNames = {"intensity", "i", "scalar_intensity", "reflectivity"};
constexpr std::array<const char*, 4> kTimeFieldNames = {"time", "t", "timestamp", "offset_time"};

// double → float without the undefined behaviour of an out-of-range cast: ±inf beyond the range
// (as a float32 field of a binary file holds such a value).
inline float narrowToFloat(double d) {
  if (std::fabs(d) > std::numeric_limits<float>::max()) return static_cast<float>(std::copysign(HUGE_VAL, d));
  return static_cast<float>(d);
}

// `n` points (zero), with intensity and time fields of the same length when asked for.
inline geometry::PointCloud cloudWithFields(std::size_t n, bool intensity, bool time) {
  geometry::PointCloud cloud;
  cloud.points.resize(n);
  if (intensity) cloud.intensity.resize(n);
  if (time) cloud.time.resize(n);
  return cloud;
}

// Any supported format, chosen by extension; points with NaN/Inf coordinates are dropped and
// counted in `report`.
DecodedCloud decodeCloudFile(const std::filesystem::path& file, const CloudReadOptions& options,
                             ReadReport* report);

// Both readers check the header, then decode the data it describes with every read bounds-checked,
// and leave non-finite points in the cloud (pcd_body.cpp, ply_body.cpp).
DecodedCloud readPcdFile(const std::filesystem::path& file);
DecodedCloud readPlyFile(const std::filesystem::path& file);
// pcl_clouds.cpp: PCL's PCD writer, to a temporary file renamed over `file` on success.
void writePcdWithPcl(const std::filesystem::path& file, const geometry::PointCloud& cloud,
                     PcdEncoding encoding, bool double_coordinates);
// ply_writer.cpp: vertices only, binary_little_endian or ASCII with round-trip precision.
void writePlyFile(const std::filesystem::path& file, const geometry::PointCloud& cloud, bool binary,
                  bool double_coordinates);

}  // namespace mapstation::io::detail
