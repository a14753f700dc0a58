#pragma once
// KITTI-style `.bin` scans: headerless little-endian float32 records, one per point.
// The layout cannot be guessed from the file: a file of 12 × 16 × k bytes is a whole number of
// records in both layouts (gtsam_points' kitti_00 files are like that and hold xyz only), so the
// caller says which one it is.
#include <filesystem>

#include "mapstation/geometry/point_cloud.hpp"
#include "mapstation/io/error.hpp"

namespace mapstation::io {

enum class KittiBinLayout {
  XyzIntensity,  // x y z intensity, 16 bytes a point (KITTI odometry velodyne/*.bin)
  Xyz,           // x y z, 12 bytes a point (gtsam_points test data, many simulators)
};

// Bytes of one record in `layout` (16 or 12).
std::size_t kittiBinRecordSize(KittiBinLayout layout);
const char* kittiBinLayoutName(KittiBinLayout layout);

// A size that is not a whole number of records fails naming the byte offset of the truncated
// record. An empty file is an empty cloud. Points with NaN/Inf coordinates are dropped and
// counted in `report`.
geometry::PointCloud readKittiBin(const std::filesystem::path& file, KittiBinLayout layout,
                                  ReadReport* report = nullptr);

// Coordinates are narrowed to float32. With XyzIntensity a cloud without intensity writes 0.
// Written through a temporary file renamed into place.
void writeKittiBin(const std::filesystem::path& file, const geometry::PointCloud& cloud,
                   KittiBinLayout layout = KittiBinLayout::XyzIntensity);

}  // namespace mapstation::io
