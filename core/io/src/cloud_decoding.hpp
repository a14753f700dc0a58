#pragma once
// Inside io: a cloud as decoded from a file together with what `describePointCloud` reports about
// the file itself. The PCL-backed functions live in pcl_clouds.cpp, the only PCL translation unit.
#include <filesystem>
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

// Any supported format, chosen by extension; points with NaN/Inf coordinates are dropped and
// counted in `report`.
DecodedCloud decodeCloudFile(const std::filesystem::path& file, const CloudReadOptions& options,
                             ReadReport* report);

// pcl_clouds.cpp: the header is validated by our own code first, then PCL decodes the data.
// These leave non-finite points in the cloud.
DecodedCloud readPcdWithPcl(const std::filesystem::path& file);
DecodedCloud readPlyWithPcl(const std::filesystem::path& file);
void writePcdWithPcl(const std::filesystem::path& file, const geometry::PointCloud& cloud,
                     PcdEncoding encoding, bool double_coordinates);
// Binary PLY of a non-empty cloud goes to PCL; ASCII PLY and empty clouds to
// writePlyAsciiOrEmpty (ply_writer.cpp), because PCL's ASCII writer keeps only 6 digits and its
// binary writer refuses empty clouds.
void writePlyWithPcl(const std::filesystem::path& file, const geometry::PointCloud& cloud, bool binary,
                     bool double_coordinates);
void writePlyAsciiOrEmpty(const std::filesystem::path& file, const geometry::PointCloud& cloud, bool binary,
                          bool double_coordinates);

}  // namespace mapstation::io::detail
