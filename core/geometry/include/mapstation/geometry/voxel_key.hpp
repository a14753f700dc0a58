#pragma once
// The voxel key and voxel index shared by every voxel structure (odometry's voxel map, NDT's
// cells, the downsampler): integer voxel coordinates, their hash, and an open-addressing index
// from a voxel to a dense slot number. It replaces std::unordered_map because the solvers look up
// several voxels per point per iteration and node-based maps are too slow for that.
#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

namespace mapstation::geometry {

struct VoxelKey {
  std::int32_t x = 0, y = 0, z = 0;
  bool operator==(const VoxelKey& o) const { return x == o.x && y == o.y && z == o.z; }
  bool operator!=(const VoxelKey& o) const { return !(*this == o); }
  VoxelKey offset(int dx, int dy, int dz) const { return {x + dx, y + dy, z + dz}; }
};

// floor(p * inverse_size) per axis. Callers keep coordinates far inside the int32 range
// (|p| / size < 2^31), e.g. the odometry drops points beyond max_range and its map is local.
inline VoxelKey voxelKeyOf(const Eigen::Vector3d& p, double inverse_size) {
  return {static_cast<std::int32_t>(std::floor(p.x() * inverse_size)),
          static_cast<std::int32_t>(std::floor(p.y() * inverse_size)),
          static_cast<std::int32_t>(std::floor(p.z() * inverse_size))};
}

// The same key for a point that may be anything: none for a non-finite point or one whose voxel
// coordinates lie outside [-limit, limit) (limit <= 2^30), so callers can drop those points.
inline std::optional<VoxelKey> voxelKeyWithin(const Eigen::Vector3d& p, double inverse_size, std::int64_t limit) {
  const Eigen::Vector3d s = p * inverse_size;
  if (!s.allFinite() || s.cwiseAbs().maxCoeff() > 1e9) return std::nullopt;
  std::int64_t c[3];
  for (int a = 0; a < 3; ++a) {
    c[a] = static_cast<std::int64_t>(std::floor(s[a]));
    if (c[a] < -limit || c[a] >= limit) return std::nullopt;
  }
  return VoxelKey{static_cast<std::int32_t>(c[0]), static_cast<std::int32_t>(c[1]), static_cast<std::int32_t>(c[2])};
}

// A 64-bit mix of the three coordinates (the splitmix64 finalizer), so that neighbouring voxels
// spread over the whole table even with linear probing.
inline std::uint64_t hashVoxelKey(const VoxelKey& k) {
  std::uint64_t h = (static_cast<std::uint64_t>(static_cast<std::uint32_t>(k.x)) << 42) ^
                    (static_cast<std::uint64_t>(static_cast<std::uint32_t>(k.y)) << 21) ^
                    static_cast<std::uint64_t>(static_cast<std::uint32_t>(k.z));
  h ^= h >> 30;
  h *= 0xbf58476d1ce4e5b9ULL;
  h ^= h >> 27;
  h *= 0x94d049bb133111ebULL;
  h ^= h >> 31;
  return h;
}

// Maps keys to slots 0..n-1 in insertion order. Linear probing over a power-of-two table kept at
// most half full; the table holds 4-byte slot numbers only (the keys sit once, by slot), so the
// odometry's map, which drops far voxels and rebuilds the table every scan, stays small to rehash.
// There is no erase: owners compact their slots and call rebuild(). Results never depend on the
// hash (slots follow insertion order), only the speed does.
class VoxelIndex {
 public:
  static constexpr std::int32_t kAbsent = -1;

  void clear() {
    keys_.clear();
    table_.assign(table_.size(), kAbsent);
  }
  // Room for `count` keys without growing the table.
  void reserve(std::size_t count) {
    keys_.reserve(count);
    if (table_.size() < 2 * count) rehash(capacityFor(count));
  }
  std::size_t size() const { return keys_.size(); }
  const VoxelKey& key(std::size_t slot) const { return keys_[slot]; }

  std::int32_t find(const VoxelKey& key) const {
    if (table_.empty()) return kAbsent;
    const std::size_t mask = table_.size() - 1;
    for (std::size_t i = hashVoxelKey(key) & mask;; i = (i + 1) & mask) {
      const std::int32_t slot = table_[i];
      if (slot == kAbsent || keys_[static_cast<std::size_t>(slot)] == key) return slot;
    }
  }

  // The slot of `key`, adding it as the next slot when absent; `added` tells which happened.
  std::int32_t findOrAdd(const VoxelKey& key, bool& added) {
    if (2 * (keys_.size() + 1) > table_.size()) rehash(capacityFor(keys_.size() + 1));
    const std::size_t mask = table_.size() - 1;
    for (std::size_t i = hashVoxelKey(key) & mask;; i = (i + 1) & mask) {
      const std::int32_t slot = table_[i];
      if (slot == kAbsent) {
        table_[i] = static_cast<std::int32_t>(keys_.size());
        keys_.push_back(key);
        added = true;
        return table_[i];
      }
      if (keys_[static_cast<std::size_t>(slot)] == key) {
        added = false;
        return slot;
      }
    }
  }
  std::int32_t findOrAdd(const VoxelKey& key) {
    bool added = false;
    return findOrAdd(key, added);
  }

  // Replaces the keys (slot i gets keys[i]) and rebuilds the table.
  void rebuild(std::vector<VoxelKey> keys) {
    keys_ = std::move(keys);
    rehash(capacityFor(keys_.size()));
  }

 private:
  static std::size_t capacityFor(std::size_t count) {
    std::size_t capacity = 64;
    while (capacity < 2 * count) capacity *= 2;
    return capacity;
  }
  void rehash(std::size_t capacity) {
    table_.assign(capacity, kAbsent);
    const std::size_t mask = capacity - 1;
    for (std::size_t slot = 0; slot < keys_.size(); ++slot) {
      std::size_t i = hashVoxelKey(keys_[slot]) & mask;
      while (table_[i] != kAbsent) i = (i + 1) & mask;
      table_[i] = static_cast<std::int32_t>(slot);
    }
  }

  std::vector<VoxelKey> keys_;       // by slot
  std::vector<std::int32_t> table_;  // hash position -> slot, kAbsent when empty
};

}  // namespace mapstation::geometry
