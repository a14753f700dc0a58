#pragma once
// Inside io: a cloud as decoded from a file together with what `describePointCloud` reports about
// the file itself. PCD is read by our own code (pcd_header.cpp, pcd_body.cpp); the PCL-backed
// functions (PLY reading, PCD and binary PLY writing) live in pcl_clouds.cpp, the only PCL
// translation unit.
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

// Both readers validate the header with our own code first and leave non-finite points in the
// cloud. PCD (pcd_body.cpp): our decoder reads the data, from the header we validated.
DecodedCloud readPcdFile(const std::filesystem::path& file);
// PLY (pcl_clouds.cpp): PCL decodes the data.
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
