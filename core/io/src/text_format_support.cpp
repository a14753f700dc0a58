#include "text_format_support.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>

#include "mapstation/geometry/rotation.hpp"
#include "mapstation/io/error.hpp"

namespace mapstation::io::detail {

void appendNumber(std::string& out, double value) {
  char buffer[32];
  const int n = std::snprintf(buffer, sizeof buffer, "%.17g", value);
  out.append(buffer, static_cast<std::size_t>(n));
}

void appendFixed(std::string& out, double value) {
  // Fixed notation of 1e308 needs 309 digits; anything that large is not a time stamp, but the
  // buffer still has to hold it rather than truncate.
  char buffer[400];
  const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, value, std::chars_format::fixed);
  if (ec != std::errc()) {
    appendNumber(out, value);
    return;
  }
  out.append(buffer, end);
}

void parseNumbers(const TextReader& reader, const std::vector<std::string_view>& tokens,
                  std::size_t first, std::size_t count, const char* const* names, double* out) {
  for (std::size_t i = 0; i < count; ++i) out[i] = reader.toDouble(tokens[first + i], names[i]);
}

bool looksNumeric(std::string_view token) {
  token = trim(token);
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  if (token.empty()) return false;
  double value = 0.0;
  const auto [ptr, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
  return ec == std::errc() && ptr == token.data() + token.size();
}

Eigen::Matrix3d rotationFromRoundedMatrix(const std::filesystem::path& file, std::size_t line,
                                          const Eigen::Matrix3d& M) {
  if (!M.allFinite()) failAtLine(file, line, "rotation has a non-finite entry");
  const double error = (M * M.transpose() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (error > kRotationRoundingTolerance) {
    char text[160];
    std::snprintf(text, sizeof text,
                  "rotation block is not a rotation (max |R R^T - I| = %.3g, more than print "
                  "rounding explains)",
                  error);
    failAtLine(file, line, text);
  }
  if (M.determinant() < 0.0) {
    failAtLine(file, line, "rotation block has determinant -1 (a reflection, not a rotation)");
  }
  return geometry::nearestRotation(M);
}

Eigen::Quaterniond normalizedQuaternionOrFail(const std::filesystem::path& file, std::size_t line,
                                              double qx, double qy, double qz, double qw) {
  Eigen::Quaterniond q(qw, qx, qy, qz);
  const double norm = q.norm();
  if (!std::isfinite(norm)) failAtLine(file, line, "quaternion has a non-finite entry");
  // A unit quaternion printed with even two digits keeps a norm near 1; near 0 it names no
  // rotation at all and normalizing would amplify noise into an arbitrary orientation.
  if (norm < 1e-6) failAtLine(file, line, "quaternion has norm ~0 (it is not a rotation)");
  q.coeffs() /= norm;
  return q;
}

void checkFinitePose(const std::filesystem::path& file, const geometry::Pose3& pose,
                     const std::string& what) {
  if (!pose.matrix().allFinite()) fail(file, what + " has a non-finite value; nothing was written");
}

}  // namespace mapstation::io::detail
