#pragma once
// Internal helpers shared by the text pose formats (IMU, trajectories, scan poses, pose graphs):
// number formatting that reads back bit-identical, and validation of the rotations and
// quaternions found in text files. Not installed: only io/src includes it.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "mapstation/geometry/se3.hpp"
#include "mapstation/io/text_reader.hpp"

namespace mapstation::io::detail {

// Largest entry of |M M^T - I| still taken as print rounding and projected onto SO(3). Six
// significant digits (HDMapping's and BALM's default output) leave errors around 1e-6; a matrix
// off by more than 1e-3 is not a rounded rotation and is refused instead of silently "repaired".
constexpr double kRotationRoundingTolerance = 1e-3;

// Appends `value` with 17 significant digits (%.17g): every double reads back identical.
void appendNumber(std::string& out, double value);
// Appends the shortest plain decimal (no exponent) that reads back identical. Used for
// nanosecond stamps, which HDMapping's CSV readers expect as plain decimals.
void appendFixed(std::string& out, double value);

// Parses tokens[first .. first+count) into out[0 .. count) with the reader's strict parser;
// `names` (count entries) name the columns in error messages.
void parseNumbers(const TextReader& reader, const std::vector<std::string_view>& tokens,
                  std::size_t first, std::size_t count, const char* const* names, double* out);

// True when `token` is a complete number (no exception, for format sniffing).
bool looksNumeric(std::string_view token);

// The rotation nearest to M when M is one up to print rounding; otherwise fails at `line`
// (non-finite entries, not orthonormal within kRotationRoundingTolerance, or a reflection).
Eigen::Matrix3d rotationFromRoundedMatrix(const std::filesystem::path& file, std::size_t line,
                                          const Eigen::Matrix3d& M);

// The normalized quaternion; fails at `line` when its norm is ~0 (it names no rotation).
Eigen::Quaterniond normalizedQuaternionOrFail(const std::filesystem::path& file, std::size_t line,
                                              double qx, double qy, double qz, double qw);

// Writers refuse to put NaN/Inf into a file: fails naming the file and `what` (e.g. "pose 12").
void checkFinitePose(const std::filesystem::path& file, const geometry::Pose3& pose,
                     const std::string& what);

}  // namespace mapstation::io::detail
