#pragma once
// Per-scan pose lists: RESSO `.reg` and HDMapping `.mri` / `.mrp`. All three hold a count, then
// per scan a file name and a 4x4 matrix (T_world_scan). Files written with 6 significant digits
// are accepted (rotation re-orthonormalized); we write full precision.
#include <filesystem>
#include <string>
#include <vector>

#include "mapstation/geometry/se3.hpp"

namespace mapstation::io {

struct ScanPose {
  std::string file;  // as written in the pose file (often relative to it)
  geometry::Pose3 pose = geometry::Pose3::Identity();
};

std::vector<ScanPose> readScanPoses(const std::filesystem::path& file);
void writeScanPoses(const std::filesystem::path& file, const std::vector<ScanPose>& poses);

}  // namespace mapstation::io
