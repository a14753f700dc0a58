#pragma once
// Private helper: a voxel's integer coordinates packed into one 64-bit key (21 bits per axis), so
// voxels sort and hash as plain integers. Coordinates beyond +-2^20 voxels (over 50 km at 5 cm)
// do not fit; packVoxel reports them so callers can drop those points.
#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <vector>

namespace mapstation::registration::detail {

constexpr std::int64_t kVoxelOffset = std::int64_t{1} << 20;
constexpr std::uint64_t kInvalidVoxel = ~std::uint64_t{0};

inline std::uint64_t packVoxel(std::int64_t x, std::int64_t y, std::int64_t z) {
  const std::int64_t ux = x + kVoxelOffset, uy = y + kVoxelOffset, uz = z + kVoxelOffset;
  constexpr std::int64_t kLimit = std::int64_t{1} << 21;
  if (ux < 0 || uy < 0 || uz < 0 || ux >= kLimit || uy >= kLimit || uz >= kLimit) return kInvalidVoxel;
  return (static_cast<std::uint64_t>(ux) << 42) | (static_cast<std::uint64_t>(uy) << 21) | static_cast<std::uint64_t>(uz);
}

// The key of the voxel holding p; kInvalidVoxel for non-finite or far points.
inline std::uint64_t voxelOf(const Eigen::Vector3d& p, double inverse_size) {
  const Eigen::Vector3d s = p * inverse_size;
  if (!s.allFinite() || s.cwiseAbs().maxCoeff() > 1e9) return kInvalidVoxel;
  return packVoxel(static_cast<std::int64_t>(std::floor(s.x())), static_cast<std::int64_t>(std::floor(s.y())),
                   static_cast<std::int64_t>(std::floor(s.z())));
}

// The neighbour at integer offset (dx, dy, dz); kInvalidVoxel off the grid.
inline std::uint64_t neighbourVoxel(std::uint64_t key, int dx, int dy, int dz) {
  constexpr std::uint64_t kMask = (std::uint64_t{1} << 21) - 1;
  const auto x = static_cast<std::int64_t>((key >> 42) & kMask) - kVoxelOffset;
  const auto y = static_cast<std::int64_t>((key >> 21) & kMask) - kVoxelOffset;
  const auto z = static_cast<std::int64_t>(key & kMask) - kVoxelOffset;
  return packVoxel(x + dx, y + dy, z + dz);
}

// splitmix64 finalizer: spreads neighbouring keys over a hash table.
inline std::uint64_t mixVoxel(std::uint64_t h) {
  h ^= h >> 30;
  h *= 0xbf58476d1ce4e5b9ULL;
  h ^= h >> 27;
  h *= 0x94d049bb133111ebULL;
  h ^= h >> 31;
  return h;
}

// Open-addressing map from voxel key to a dense index (insert-only, linear probing, at most half
// full). Much faster than std::unordered_map for the per-point lookups of NDT.
class VoxelTable {
 public:
  static constexpr std::int32_t kAbsent = -1;
  void reserve(std::size_t count) {
    std::size_t size = 16;
    while (size < 2 * count) size <<= 1;
    keys_.assign(size, kInvalidVoxel);
    values_.assign(size, kAbsent);
  }
  // Requires reserve() for at least the number of inserted keys.
  void insert(std::uint64_t key, std::int32_t value) {
    const std::size_t mask = keys_.size() - 1;
    for (std::size_t i = mixVoxel(key) & mask;; i = (i + 1) & mask) {
      if (keys_[i] == kInvalidVoxel || keys_[i] == key) {
        keys_[i] = key;
        values_[i] = value;
        return;
      }
    }
  }
  // The value stored for key, or `value` after inserting it when the key is new.
  std::int32_t findOrInsert(std::uint64_t key, std::int32_t value) {
    const std::size_t mask = keys_.size() - 1;
    for (std::size_t i = mixVoxel(key) & mask;; i = (i + 1) & mask) {
      if (keys_[i] == key) return values_[i];
      if (keys_[i] == kInvalidVoxel) {
        keys_[i] = key;
        values_[i] = value;
        return value;
      }
    }
  }
  std::int32_t find(std::uint64_t key) const {
    if (keys_.empty() || key == kInvalidVoxel) return kAbsent;
    const std::size_t mask = keys_.size() - 1;
    for (std::size_t i = mixVoxel(key) & mask;; i = (i + 1) & mask) {
      if (keys_[i] == key) return values_[i];
      if (keys_[i] == kInvalidVoxel) return kAbsent;
    }
  }

 private:
  std::vector<std::uint64_t> keys_;
  std::vector<std::int32_t> values_;
};

}  // namespace mapstation::registration::detail
