#pragma once
// Preprocessing shared by every registration method: a range / NaN filter and a hash-based voxel
// downsampler. Both give the same output for any thread count (the per-point work runs in
// parallel, the accumulation in input order).
#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace mapstation::registration {

// Keeps the finite points whose distance from the origin (the sensor) lies in [min_range,
// max_range]; max_range <= 0 means no upper limit. Input order is kept.
std::vector<Eigen::Vector3d> filterRange(const std::vector<Eigen::Vector3d>& points, double min_range,
                                         double max_range, int threads = 1);

// Voxel coordinates registration keeps: within +-2^20 voxels of the origin (over 50 km at 5 cm);
// points beyond are dropped by the downsampler and never match an NDT cell.
constexpr std::int64_t kVoxelLimit = std::int64_t{1} << 20;

// One point per occupied voxel of edge `voxel_size`: the mean of the points in it (the centroid
// represents the surface better than any single point), by geometry's downsampler with the keys
// computed on `threads` (0 = all cores). voxel_size <= 0 returns the finite points unchanged.
// Voxels come out in the order of their first point; the result does not depend on `threads`.
std::vector<Eigen::Vector3d> voxelDownsample(const std::vector<Eigen::Vector3d>& points, double voxel_size,
                                             int threads = 1);

// The number of worker threads `threads` asks for: 0 means every core, otherwise at least one.
int resolveThreads(int threads);

}  // namespace mapstation::registration
