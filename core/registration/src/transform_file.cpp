#include "mapstation/registration/transform_file.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>
#include <vector>

#include "mapstation/io/error.hpp"

namespace mapstation::registration {

geometry::Pose3 readTransformFile(const std::filesystem::path& file) {
  const std::string text = io::readWholeFile(file);
  std::istringstream lines(text);
  std::string line;
  std::vector<double> values;
  std::size_t line_number = 0;
  while (std::getline(lines, line)) {
    ++line_number;
    if (const auto hash = line.find('#'); hash != std::string::npos) line.resize(hash);
    std::istringstream words(line);
    std::string word;
    while (words >> word) {
      char* end = nullptr;
      const double v = std::strtod(word.c_str(), &end);
      if (end != word.c_str() + word.size() || !std::isfinite(v)) {
        io::failAtLine(file, line_number, "'" + word + "' is not a finite number");
      }
      if (values.size() == 16) io::failAtLine(file, line_number, "more than 16 numbers (a 4x4 matrix has 16)");
      values.push_back(v);
    }
  }
  if (values.size() != 16) {
    io::fail(file, "expected 16 numbers (a 4x4 matrix row by row), found " + std::to_string(values.size()));
  }
  Eigen::Matrix4d M;
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) M(r, c) = values[static_cast<std::size_t>(4 * r + c)];
  }
  if ((M.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > 1e-9) {
    io::fail(file, "the last row must be 0 0 0 1");
  }
  const Eigen::Matrix3d R = M.topLeftCorner<3, 3>();
  if ((R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-4 || R.determinant() < 0.0) {
    io::fail(file, "the top-left 3x3 block is not a rotation (orthonormal, determinant +1)");
  }
  geometry::Pose3 T = geometry::Pose3::Identity();
  T.matrix() = M;
  return geometry::orthonormalized(T);
}

std::string transformText(const geometry::Pose3& T) {
  std::string out;
  char number[40];
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) {
      std::snprintf(number, sizeof number, "%.17g", T.matrix()(r, c));
      out += number;
      out += c == 3 ? "\n" : " ";
    }
  }
  return out;
}

}  // namespace mapstation::registration
