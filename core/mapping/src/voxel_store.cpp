#include "voxel_store.hpp"

#include <algorithm>

namespace mapstation::mapping::detail {
namespace {

// Pending records are merged once they outnumber this (or the merged set), so the sort cost
// stays O(n log n) overall and the pending buffer never dominates memory.
constexpr std::size_t kMinPendingBeforeCompact = std::size_t{1} << 21;

}  // namespace

void sortAndMerge(std::vector<VoxelRecord>& records) {
  std::sort(records.begin(), records.end(), [](const VoxelRecord& a, const VoxelRecord& b) { return a.key < b.key; });
  std::size_t out = 0;
  for (std::size_t i = 0; i < records.size(); ++i) {
    if (out > 0 && records[out - 1].key == records[i].key) {
      records[out - 1].count += records[i].count;
      records[out - 1].z_sum_um += records[i].z_sum_um;
    } else {
      records[out++] = records[i];
    }
  }
  records.resize(out);
}

void VoxelStore::add(const std::vector<VoxelRecord>& records) {
  pending_.insert(pending_.end(), records.begin(), records.end());
  if (pending_.size() >= std::max(kMinPendingBeforeCompact, merged_.size())) compact();
}

const std::vector<VoxelRecord>& VoxelStore::records() {
  compact();
  return merged_;
}

void VoxelStore::compact() {
  if (pending_.empty()) return;
  sortAndMerge(pending_);
  std::vector<VoxelRecord> out;
  out.reserve(merged_.size() + pending_.size());
  std::size_t i = 0, j = 0;
  while (i < merged_.size() || j < pending_.size()) {
    if (j == pending_.size() || (i < merged_.size() && merged_[i].key < pending_[j].key)) {
      out.push_back(merged_[i++]);
    } else if (i == merged_.size() || pending_[j].key < merged_[i].key) {
      out.push_back(pending_[j++]);
    } else {
      VoxelRecord r = merged_[i++];
      r.count += pending_[j].count;
      r.z_sum_um += pending_[j++].z_sum_um;
      out.push_back(r);
    }
  }
  merged_ = std::move(out);
  pending_.clear();
  pending_.shrink_to_fit();
}

}  // namespace mapstation::mapping::detail
