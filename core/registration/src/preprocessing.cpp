#include "mapstation/registration/preprocessing.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <utility>

#include "mapstation/geometry/voxel_downsample.hpp"
#include "parallel.hpp"

namespace mapstation::registration {

std::vector<Eigen::Vector3d> filterRange(const std::vector<Eigen::Vector3d>& points, double min_range,
                                         double max_range, int threads) {
  const double min2 = min_range > 0.0 ? min_range * min_range : 0.0;
  const double max2 = max_range > 0.0 ? max_range * max_range : INFINITY;
  // Flags in parallel, then a serial compaction keeps the input order.
  std::vector<std::uint8_t> keep(points.size());
  detail::Parallel parallel(threads);
  parallel.forRange(points.size(), 4096, [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i) {
      const double r2 = points[i].squaredNorm();
      keep[i] = points[i].allFinite() && r2 >= min2 && r2 <= max2;
    }
  });
  std::vector<Eigen::Vector3d> out;
  out.reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (keep[i]) out.push_back(points[i]);
  }
  return out;
}

std::vector<Eigen::Vector3d> voxelDownsample(const std::vector<Eigen::Vector3d>& points, double voxel_size,
                                             int threads) {
  if (!(voxel_size > 0.0)) return filterRange(points, 0.0, 0.0, threads);
  const double inverse = 1.0 / voxel_size;
  detail::Parallel parallel(threads);
  // The keys in parallel (the floors are most of the arithmetic) ...
  std::vector<std::optional<geometry::VoxelKey>> keys(points.size());
  parallel.forRange(points.size(), 4096, [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i) keys[i] = geometry::voxelKeyWithin(points[i], inverse, kVoxelLimit);
  });
  // ... then the shared downsampler's one serial pass: each voxel's sum is accumulated in input
  // order and voxels come out in order of their first point, so the output is the same for any
  // thread count.
  geometry::VoxelAccumulator accumulator(voxel_size);
  accumulator.addKeyed(points, keys);
  return accumulator.centroidPoints();
}

}  // namespace mapstation::registration
