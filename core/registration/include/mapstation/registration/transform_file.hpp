#pragma once
// The 4x4 transform text file of `mapstation register --init / -o` (and of small_gicp's
// T_target_source.txt): 16 numbers, the homogeneous matrix row by row, whitespace separated,
// '#' comments allowed. The last row must be 0 0 0 1 and the rotation orthonormal within 1e-4
// (it is re-orthonormalized, since such files are often written with 6 digits).
#include <filesystem>
#include <string>

#include "mapstation/geometry/se3.hpp"

namespace mapstation::registration {

// Throws io::IoError naming the file (and the line) and the problem.
geometry::Pose3 readTransformFile(const std::filesystem::path& file);
// Full precision (17 significant digits), four lines.
std::string transformText(const geometry::Pose3& T);

}  // namespace mapstation::registration
