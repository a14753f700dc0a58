#include "mapstation/pipeline/voxel_downsample.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace mapstation::pipeline {
namespace {

// Voxel indices stay well inside int64 so that floor() and the hash never overflow.
constexpr double kMaxVoxelIndex = 4.0e18;

std::int64_t voxelIndex(double coordinate, double voxel_size) {
  const double v = std::floor(coordinate / voxel_size);
  if (!(std::fabs(v) < kMaxVoxelIndex)) {
    throw std::invalid_argument("a point at " + std::to_string(coordinate) +
                                " m is too far out for voxels of " + std::to_string(voxel_size) + " m");
  }
  return static_cast<std::int64_t>(v);
}

}  // namespace

std::size_t VoxelAccumulator::KeyHash::operator()(const Key& k) const {
  // Three large odd multipliers spread neighbouring voxels over the buckets (the usual spatial
  // hash); unsigned arithmetic so that wrap-around is defined.
  const auto x = static_cast<std::uint64_t>(k.x) * 73856093ULL;
  const auto y = static_cast<std::uint64_t>(k.y) * 19349669ULL;
  const auto z = static_cast<std::uint64_t>(k.z) * 83492791ULL;
  return static_cast<std::size_t>(x ^ y ^ z);
}

VoxelAccumulator::VoxelAccumulator(double voxel_size) : voxel_size_(voxel_size) {
  if (!std::isfinite(voxel_size) || voxel_size <= 0.0) {
    throw std::invalid_argument("the voxel size must be a positive number of metres, got " +
                                std::to_string(voxel_size));
  }
}

void VoxelAccumulator::add(const geometry::PointCloud& cloud) {
  if (!cloud.isConsistent()) throw std::invalid_argument("point cloud fields differ in length");
  // An empty cloud carries no field information; it must not drop fields of the others.
  if (cloud.empty()) return;
  has_intensity_ = has_intensity_ && cloud.hasIntensity();
  has_time_ = has_time_ && cloud.hasTime();
  has_rgb_ = has_rgb_ && cloud.hasRgb();
  any_cloud_ = true;

  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3d& p = cloud.points[i];
    if (!p.allFinite()) {
      ++skipped_non_finite_;
      continue;
    }
    const Key key{voxelIndex(p.x(), voxel_size_), voxelIndex(p.y(), voxel_size_),
                  voxelIndex(p.z(), voxel_size_)};
    const auto [it, inserted] = index_.try_emplace(key, voxels_.size());
    if (inserted) voxels_.emplace_back();
    Sums& s = voxels_[it->second];
    s.x += p.x();
    s.y += p.y();
    s.z += p.z();
    if (has_intensity_) s.intensity += cloud.intensity[i];
    if (has_time_) s.time += cloud.time[i];
    if (has_rgb_) {
      s.r += cloud.rgb[i][0];
      s.g += cloud.rgb[i][1];
      s.b += cloud.rgb[i][2];
    }
    ++s.count;
    ++points_added_;
  }
}

geometry::PointCloud VoxelAccumulator::centroids() const {
  geometry::PointCloud out;
  const std::size_t n = voxels_.size();
  out.points.reserve(n);
  const bool intensity = any_cloud_ && has_intensity_;
  const bool time = any_cloud_ && has_time_;
  const bool rgb = any_cloud_ && has_rgb_;
  if (intensity) out.intensity.reserve(n);
  if (time) out.time.reserve(n);
  if (rgb) out.rgb.reserve(n);
  for (const Sums& s : voxels_) {
    const double c = static_cast<double>(s.count);
    out.points.emplace_back(s.x / c, s.y / c, s.z / c);
    if (intensity) out.intensity.push_back(static_cast<float>(s.intensity / c));
    if (time) out.time.push_back(s.time / c);
    if (rgb) {
      const auto channel = [c](double sum) { return static_cast<std::uint16_t>(std::lround(sum / c)); };
      out.rgb.push_back({channel(s.r), channel(s.g), channel(s.b)});
    }
  }
  return out;
}

geometry::PointCloud voxelDownsample(const geometry::PointCloud& cloud, double voxel_size) {
  VoxelAccumulator accumulator(voxel_size);
  accumulator.add(cloud);
  return accumulator.centroids();
}

}  // namespace mapstation::pipeline
