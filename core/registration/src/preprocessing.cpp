#include "mapstation/registration/preprocessing.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>

#include "parallel.hpp"
#include "voxel_key.hpp"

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
  // The keys in parallel (the floors and packing are most of the arithmetic) ...
  std::vector<std::uint64_t> keys(points.size());
  parallel.forRange(points.size(), 4096, [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i) keys[i] = detail::voxelOf(points[i], inverse);
  });
  // ... then one serial pass over a flat hash table: each voxel's sum is accumulated in input
  // order and voxels come out in order of their first point, so the output is the same for any
  // thread count (and a sort of all points is avoided: this pass is a few ns per point).
  detail::VoxelTable table;
  table.reserve(points.size());
  std::vector<Eigen::Vector3d> sums;
  std::vector<std::uint32_t> counts;
  sums.reserve(points.size() / 4 + 16);
  counts.reserve(points.size() / 4 + 16);
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (keys[i] == detail::kInvalidVoxel) continue;
    const std::int32_t slot = table.findOrInsert(keys[i], static_cast<std::int32_t>(sums.size()));
    if (slot == static_cast<std::int32_t>(sums.size())) {
      sums.push_back(points[i]);
      counts.push_back(1);
    } else {
      sums[static_cast<std::size_t>(slot)] += points[i];
      ++counts[static_cast<std::size_t>(slot)];
    }
  }
  for (std::size_t v = 0; v < sums.size(); ++v) sums[v] /= static_cast<double>(counts[v]);
  return sums;
}

}  // namespace mapstation::registration
