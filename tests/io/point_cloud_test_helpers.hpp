#pragma once
// Shared by the point-cloud io tests: checking that an IoError names the file, where and the
// problem; a synthetic cloud with every field; and a byte-level file patcher for corrupt inputs.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <random>
#include <string>

#include "mapstation/geometry/point_cloud.hpp"
#include "io_error_expectations.hpp"
#include "mapstation/io/error.hpp"

namespace mapstation::test::clouds {

// An IoError naming `file` and containing `problem`, its location starting with `location`
// (e.g. "byte", "line 3"; empty accepts any).
inline void expectCloudError(const std::function<void()>& action, const std::filesystem::path& file,
                             const std::string& problem, const std::string& location = "") {
  expectIoErrorWhere(action, file, problem, location, LocationMatch::Prefix);
}

// `n` points spread over ±`extent` metres with integer intensities 0..65535 (so LAS stores them
// exactly), times 0..0.1 s offset by `time_base`, and 16-bit colours.
inline geometry::PointCloud syntheticCloud(std::size_t n, double extent = 50.0, double time_base = 0.0,
                                           unsigned seed = 7) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> coordinate(-extent, extent);
  std::uniform_int_distribution<int> intensity(0, 65535), colour(0, 65535);
  geometry::PointCloud c;
  for (std::size_t i = 0; i < n; ++i) {
    c.points.emplace_back(coordinate(rng), coordinate(rng), coordinate(rng) * 0.1);
    c.intensity.push_back(static_cast<float>(intensity(rng)));
    c.time.push_back(time_base + 0.1 * static_cast<double>(i) / static_cast<double>(n));
    c.rgb.push_back({static_cast<std::uint16_t>(colour(rng)), static_cast<std::uint16_t>(colour(rng)),
                     static_cast<std::uint16_t>(colour(rng))});
  }
  return c;
}

inline std::string readBytes(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

inline void writeBytes(const std::filesystem::path& file, const std::string& bytes) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

}  // namespace mapstation::test::clouds
