#pragma once
// Per-scan pose lists: RESSO `.reg` and HDMapping `.mri` / `.mrp`. All three hold a count, then
// per scan a file name (its own line) and a 4x4 matrix (T_world_scan), one row per line, the last
// row `0 0 0 1`. Files written with 6 significant digits are accepted (rotation
// re-orthonormalized); we write full precision (17 significant digits).
// A count that does not match the entries, a short matrix, a non-numeric or NaN entry, or a
// matrix that is clearly not a rigid transform is an IoError naming the file and line.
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
// Written through a temporary file and a rename. Names must be non-empty single lines without
// leading/trailing blanks (HDMapping itself reads only up to the first blank); poses finite.
void writeScanPoses(const std::filesystem::path& file, const std::vector<ScanPose>& poses);

}  // namespace mapstation::io
