#pragma once
// The 3D evidence of flatten: per voxel, how many points fell into it and their mean height.
// Kept as one vector sorted by key (cell index of the 2D area, then height index), so the
// voxels of a grid column are contiguous and in height order, and memory is ~16 bytes per
// distinct voxel however many scans saw it.
#include <cstdint>
#include <vector>

namespace mapstation::mapping::detail {

struct VoxelRecord {
  std::uint64_t key = 0;  // (cell << kLevelBits) | (level + kLevelBias)
  std::uint32_t count = 0;
  std::int64_t z_sum_um = 0;  // sum of heights in micrometres: integer, so merge order does not matter

  double meanZ() const { return static_cast<double>(z_sum_um) * 1e-6 / count; }
};

constexpr int kLevelBits = 24;
constexpr std::int64_t kLevelBias = std::int64_t{1} << (kLevelBits - 1);

inline std::uint64_t voxelKey(std::uint64_t cell, std::int64_t level) {
  if (level < -kLevelBias) level = -kLevelBias;
  if (level >= kLevelBias) level = kLevelBias - 1;
  return (cell << kLevelBits) | static_cast<std::uint64_t>(level + kLevelBias);
}
inline std::uint64_t cellOfKey(std::uint64_t key) { return key >> kLevelBits; }
inline std::int64_t levelOfKey(std::uint64_t key) {
  return static_cast<std::int64_t>(key & ((std::uint64_t{1} << kLevelBits) - 1)) - kLevelBias;
}

// Sorts `records` by key and merges equal keys (counts and sums added).
void sortAndMerge(std::vector<VoxelRecord>& records);

class VoxelStore {
 public:
  // Adds records (any order, duplicates allowed); merged lazily to bound the pending buffer.
  void add(const std::vector<VoxelRecord>& records);
  // Sorted, merged records.
  const std::vector<VoxelRecord>& records();

 private:
  void compact();
  std::vector<VoxelRecord> merged_, pending_;
};

}  // namespace mapstation::mapping::detail
