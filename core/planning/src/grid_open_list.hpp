#pragma once
// The open list of GridPaths' searches and of the coarse distances (private to the planner): a
// binary heap of (priority, cell) entries, each packed into one 64-bit key, the priority's float
// bits above the cell. For priorities >= 0 the integer order of the keys is the (priority, cell)
// order, and no two entries share both, so every heap pops them in the same order: the same
// paths on any machine. The heap lives in a vector the caller keeps, whose memory serves every
// search.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <vector>

namespace mapstation::planning {

class PackedOpenList {
 public:
  explicit PackedOpenList(std::vector<std::uint64_t>& storage) : heap_(storage) { heap_.clear(); }
  bool empty() const { return heap_.empty(); }
  void push(float priority, int cell) {
    std::uint32_t bits;
    std::memcpy(&bits, &priority, sizeof bits);
    heap_.push_back(static_cast<std::uint64_t>(bits) << 32 | static_cast<std::uint32_t>(cell));
    std::push_heap(heap_.begin(), heap_.end(), std::greater<std::uint64_t>());
  }
  // The entry of the least priority: its cell, its priority into `priority`.
  int pop(float& priority) {
    std::pop_heap(heap_.begin(), heap_.end(), std::greater<std::uint64_t>());
    const std::uint64_t key = heap_.back();
    heap_.pop_back();
    const std::uint32_t bits = static_cast<std::uint32_t>(key >> 32);
    std::memcpy(&priority, &bits, sizeof priority);
    return static_cast<int>(key & 0xffffffffu);
  }

 private:
  std::vector<std::uint64_t>& heap_;
};

// The octile distance between two cells: the grid searches' heuristic (8-connected, diagonal √2).
inline float octileDistance(int x, int y, int gx, int gy) {
  const double dx = std::abs(x - gx), dy = std::abs(y - gy);
  return static_cast<float>(std::max(dx, dy) + (M_SQRT2 - 1.0) * std::min(dx, dy));
}

}  // namespace mapstation::planning
