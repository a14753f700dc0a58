#include "mapstation/odometry/voxel_hash_map.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "mapstation/geometry/voxel_key.hpp"

namespace mapstation::odometry {

using geometry::VoxelIndex;
using geometry::VoxelKey;

struct VoxelHashMap::Impl {
  double voxel_size = 1.0;
  double inverse_size = 1.0;
  int max_points = 20;
  double min_spacing_squared = 0.0;
  VoxelIndex index;
  // Voxel in slot s owns points[s * max_points, s * max_points + counts[s]): one flat array, so a
  // neighbour search reads a few contiguous blocks instead of chasing per-voxel allocations.
  std::vector<Eigen::Vector3d> points;
  std::vector<int> counts;
  std::size_t point_count = 0;

  const Eigen::Vector3d* block(std::size_t slot) const { return points.data() + slot * static_cast<std::size_t>(max_points); }
  Eigen::Vector3d* block(std::size_t slot) { return points.data() + slot * static_cast<std::size_t>(max_points); }
};

VoxelHashMap::VoxelHashMap(double voxel_size, int max_points_per_voxel) : impl_(std::make_unique<Impl>()) {
  if (!(voxel_size > 0.0) || !std::isfinite(voxel_size)) {
    throw std::invalid_argument("VoxelHashMap: voxel_size must be positive, got " + std::to_string(voxel_size));
  }
  if (max_points_per_voxel < 1) {
    throw std::invalid_argument("VoxelHashMap: max_points_per_voxel must be >= 1, got " +
                                std::to_string(max_points_per_voxel));
  }
  impl_->voxel_size = voxel_size;
  impl_->inverse_size = 1.0 / voxel_size;
  impl_->max_points = max_points_per_voxel;
  // N points spread evenly over a plane crossing the voxel (area ~ size^2) are size/sqrt(N) apart.
  const double spacing = voxel_size / std::sqrt(static_cast<double>(max_points_per_voxel));
  impl_->min_spacing_squared = spacing * spacing;
}

VoxelHashMap::~VoxelHashMap() = default;
VoxelHashMap::VoxelHashMap(VoxelHashMap&&) noexcept = default;
VoxelHashMap& VoxelHashMap::operator=(VoxelHashMap&&) noexcept = default;

std::size_t VoxelHashMap::insert(const std::vector<Eigen::Vector3d>& world_points) {
  Impl& m = *impl_;
  std::size_t stored = 0;
  for (const Eigen::Vector3d& p : world_points) {
    if (!p.allFinite()) continue;
    bool added = false;
    const auto slot = static_cast<std::size_t>(m.index.findOrAdd(geometry::voxelKeyOf(p, m.inverse_size), added));
    if (added) {
      m.points.resize(m.points.size() + static_cast<std::size_t>(m.max_points));
      m.counts.push_back(0);
    }
    int& count = m.counts[slot];
    if (count >= m.max_points) continue;
    Eigen::Vector3d* block = m.block(slot);
    bool too_close = false;
    for (int j = 0; j < count && !too_close; ++j) too_close = (block[j] - p).squaredNorm() < m.min_spacing_squared;
    if (too_close) continue;
    block[count++] = p;
    ++stored;
  }
  m.point_count += stored;
  return stored;
}

std::size_t VoxelHashMap::removeFarFrom(const Eigen::Vector3d& origin, double radius) {
  Impl& m = *impl_;
  const double radius_squared = radius * radius;
  const std::size_t voxel_count = m.index.size();
  const auto stride = static_cast<std::size_t>(m.max_points);
  std::vector<VoxelKey> kept_keys;
  kept_keys.reserve(voxel_count);
  std::size_t kept = 0;
  // Compacts the surviving voxels towards the front, keeping their order, then re-indexes.
  for (std::size_t slot = 0; slot < voxel_count; ++slot) {
    const int count = m.counts[slot];
    if (count > 0 && (m.block(slot)[0] - origin).squaredNorm() > radius_squared) {
      m.point_count -= static_cast<std::size_t>(count);
      continue;
    }
    if (kept != slot) {
      std::copy(m.points.begin() + static_cast<std::ptrdiff_t>(slot * stride),
                m.points.begin() + static_cast<std::ptrdiff_t>(slot * stride + static_cast<std::size_t>(count)),
                m.points.begin() + static_cast<std::ptrdiff_t>(kept * stride));
      m.counts[kept] = count;
    }
    kept_keys.push_back(m.index.key(slot));
    ++kept;
  }
  const std::size_t removed = voxel_count - kept;
  if (removed == 0) return 0;
  m.points.resize(kept * stride);
  m.counts.resize(kept);
  m.index.rebuild(std::move(kept_keys));
  return removed;
}

int VoxelHashMap::nearestNeighbours(const Eigen::Vector3d& query, int k, double max_distance, Eigen::Vector3d* out_points,
                                    double* out_squared) const {
  const Impl& m = *impl_;
  if (k < 1 || m.index.size() == 0 || !query.allFinite()) return 0;
  k = std::min(k, kMaxNeighbours);
  const VoxelKey centre = geometry::voxelKeyOf(query, m.inverse_size);
  double bound = max_distance * max_distance;  // the k-th best so far once k are found
  int found = 0;

  // The centre voxel first so the bound tightens early, then the other 26; a voxel whose box is
  // farther than the bound cannot improve the result and is not even looked up.
  static constexpr int kOrder[3] = {0, -1, 1};
  for (int ix : kOrder) {
    for (int iy : kOrder) {
      for (int iz : kOrder) {
        const VoxelKey key{centre.x + ix, centre.y + iy, centre.z + iz};
        double box_distance = 0.0;
        const int offsets[3] = {ix, iy, iz};
        const std::int32_t cells[3] = {key.x, key.y, key.z};
        for (int a = 0; a < 3; ++a) {
          if (offsets[a] == 0) continue;
          // Gap between the query and the near face of the neighbouring voxel along axis a.
          const double face = (offsets[a] < 0 ? cells[a] + 1 : cells[a]) * m.voxel_size;
          const double gap = query[a] - face;
          box_distance += gap * gap;
        }
        if (box_distance > bound) continue;
        const std::int32_t slot = m.index.find(key);
        if (slot == VoxelIndex::kAbsent) continue;
        const Eigen::Vector3d* block = m.block(static_cast<std::size_t>(slot));
        const int count = m.counts[static_cast<std::size_t>(slot)];
        for (int j = 0; j < count; ++j) {
          const double d2 = (block[j] - query).squaredNorm();
          if (d2 > bound) continue;
          // Insertion into the sorted result (k is small).
          int pos = found < k ? found++ : k - 1;
          while (pos > 0 && out_squared[pos - 1] > d2) {
            out_squared[pos] = out_squared[pos - 1];
            out_points[pos] = out_points[pos - 1];
            --pos;
          }
          out_squared[pos] = d2;
          out_points[pos] = block[j];
          if (found == k) bound = out_squared[k - 1];
        }
      }
    }
  }
  return found;
}

void VoxelHashMap::clear() {
  impl_->index.clear();
  impl_->points.clear();
  impl_->counts.clear();
  impl_->point_count = 0;
}

std::size_t VoxelHashMap::voxelCount() const { return impl_->index.size(); }
std::size_t VoxelHashMap::pointCount() const { return impl_->point_count; }
double VoxelHashMap::voxelSize() const { return impl_->voxel_size; }
int VoxelHashMap::maxPointsPerVoxel() const { return impl_->max_points; }

std::vector<Eigen::Vector3d> VoxelHashMap::points() const {
  std::vector<Eigen::Vector3d> all;
  all.reserve(impl_->point_count);
  for (std::size_t slot = 0; slot < impl_->index.size(); ++slot) {
    const Eigen::Vector3d* block = impl_->block(slot);
    all.insert(all.end(), block, block + impl_->counts[slot]);
  }
  return all;
}

}  // namespace mapstation::odometry
