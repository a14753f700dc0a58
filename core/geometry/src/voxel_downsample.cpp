#include "mapstation/geometry/voxel_downsample.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace mapstation::geometry {
namespace {

std::int32_t voxelIndex(double coordinate, double voxel_size) {
  const double v = std::floor(coordinate / voxel_size);
  constexpr double kLimit = static_cast<double>(std::numeric_limits<std::int32_t>::max());
  if (!(std::fabs(v) < kLimit)) {
    throw std::invalid_argument("a point at " + std::to_string(coordinate) +
                                " m is too far out for voxels of " + std::to_string(voxel_size) + " m");
  }
  return static_cast<std::int32_t>(v);
}

}  // namespace

VoxelAccumulator::VoxelAccumulator(double voxel_size) : voxel_size_(voxel_size) {
  if (!std::isfinite(voxel_size) || voxel_size <= 0.0) {
    throw std::invalid_argument("the voxel size must be a positive number of metres, got " +
                                std::to_string(voxel_size));
  }
}

VoxelAccumulator::Sums& VoxelAccumulator::voxel(const VoxelKey& key) {
  bool added = false;
  const auto slot = static_cast<std::size_t>(index_.findOrAdd(key, added));
  if (added) voxels_.emplace_back();
  return voxels_[slot];
}

void VoxelAccumulator::add(const PointCloud& cloud) {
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
    Sums& s = voxel({voxelIndex(p.x(), voxel_size_), voxelIndex(p.y(), voxel_size_), voxelIndex(p.z(), voxel_size_)});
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

void VoxelAccumulator::addKeyed(const std::vector<Eigen::Vector3d>& points,
                                const std::vector<std::optional<VoxelKey>>& keys) {
  if (keys.size() != points.size()) throw std::invalid_argument("one voxel key per point is needed");
  if (points.empty()) return;
  has_intensity_ = has_time_ = has_rgb_ = false;
  any_cloud_ = true;
  index_.reserve(index_.size() + points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!keys[i]) continue;
    Sums& s = voxel(*keys[i]);
    s.x += points[i].x();
    s.y += points[i].y();
    s.z += points[i].z();
    ++s.count;
    ++points_added_;
  }
}

PointCloud VoxelAccumulator::centroids() const {
  PointCloud out;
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

std::vector<Eigen::Vector3d> VoxelAccumulator::centroidPoints() const {
  std::vector<Eigen::Vector3d> out;
  out.reserve(voxels_.size());
  for (const Sums& s : voxels_) {
    const double c = static_cast<double>(s.count);
    out.emplace_back(s.x / c, s.y / c, s.z / c);
  }
  return out;
}

PointCloud voxelDownsample(const PointCloud& cloud, double voxel_size) {
  VoxelAccumulator accumulator(voxel_size);
  accumulator.add(cloud);
  return accumulator.centroids();
}

std::vector<std::size_t> voxelFirstPoints(const std::vector<Eigen::Vector3d>& points,
                                          const std::vector<std::size_t>& candidates, double voxel_size) {
  VoxelIndex index;
  index.reserve(std::min<std::size_t>(candidates.size(), 1u << 20));
  const double inverse = 1.0 / voxel_size;
  std::vector<std::size_t> kept;
  kept.reserve(candidates.size() / 4 + 16);
  for (std::size_t i : candidates) {
    bool added = false;
    index.findOrAdd(voxelKeyOf(points[i], inverse), added);
    if (added) kept.push_back(i);
  }
  return kept;
}

}  // namespace mapstation::geometry
