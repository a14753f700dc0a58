#pragma once
// Shared by the text-format tests: checking that an IoError names the file, the line and the
// problem, and random poses for round trips.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <limits>
#include <random>
#include <string>

#include "mapstation/geometry/se3.hpp"
#include "io_error_expectations.hpp"
#include "mapstation/io/error.hpp"

namespace mapstation::test {

// An IoError naming `file`, exactly at `location` ("line 7", or "" for whole-file problems), and
// containing `problem`.
inline void expectIoError(const std::function<void()>& action, const std::filesystem::path& file,
                          const std::string& location, const std::string& problem) {
  expectIoErrorWhere(action, file, problem, location, LocationMatch::Exact);
}

inline void expectIoErrorAtLine(const std::function<void()>& action, const std::filesystem::path& file,
                                std::size_t line, const std::string& problem) {
  expectIoError(action, file, "line " + std::to_string(line), problem);
}

// A random rigid transform: rotation angle up to pi, translation up to `extent` metres.
inline geometry::Pose3 randomPose(std::mt19937& rng, double extent = 100.0) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  geometry::Vector6d xi;
  for (int i = 0; i < 3; ++i) xi[i] = extent * unit(rng);
  Eigen::Vector3d axis(unit(rng), unit(rng), unit(rng));
  xi.tail<3>() = axis.normalized() * (M_PI * 0.999 * std::abs(unit(rng)));
  geometry::Pose3 T = geometry::se3Exp(xi);
  T.translation() = xi.head<3>();  // translation exactly as drawn, so it is easy to compare
  return T;
}

// Largest entry difference of two 4x4 pose matrices.
inline double maxDifference(const geometry::Pose3& a, const geometry::Pose3& b) {
  return (a.matrix() - b.matrix()).cwiseAbs().maxCoeff();
}

// A few units in the last place of `value`: what a multiply-then-divide by 1e9 may cost.
inline double fewUlps(double value, double ulps = 4.0) {
  return ulps * std::numeric_limits<double>::epsilon() * std::max(1.0, std::abs(value));
}

}  // namespace mapstation::test
