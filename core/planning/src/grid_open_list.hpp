#pragma once
// The open list of GridPaths' searches and of the coarse distances (private to the planner): a
// heap of (priority, cell) entries, each packed into one 64-bit key, the priority's float bits
// above the cell. For priorities >= 0 the integer order of the keys is the (priority, cell)
// order, and two equal keys cannot be told apart, so any heap pops the same keys in the same order
// for the same pushes: the same paths on any machine. It is a 4-ary heap (half the levels of a
// binary one, an entry's four children side by side), the searches' most frequent operation. The
// heap lives in a vector the caller keeps, whose memory serves every search.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

namespace mapstation::planning {

class PackedOpenList {
 public:
  explicit PackedOpenList(std::vector<std::uint64_t>& storage) : heap_(storage) { heap_.clear(); }
  bool empty() const { return heap_.empty(); }
  void push(float priority, int cell) {
    std::uint32_t bits;
    std::memcpy(&bits, &priority, sizeof bits);
    const std::uint64_t key = static_cast<std::uint64_t>(bits) << 32 | static_cast<std::uint32_t>(cell);
    std::size_t i = heap_.size();
    heap_.push_back(key);
    while (i > 0) {
      const std::size_t parent = (i - 1) / kArity;
      if (heap_[parent] <= key) break;
      heap_[i] = heap_[parent];
      i = parent;
    }
    heap_[i] = key;
  }
  // The entry of the least priority: its cell, its priority into `priority`.
  int pop(float& priority) {
    const std::uint64_t top = heap_.front();
    const std::uint64_t last = heap_.back();
    heap_.pop_back();
    const std::size_t n = heap_.size();
    if (n > 0) {
      std::size_t i = 0;
      for (;;) {
        const std::size_t first = kArity * i + 1;
        if (first >= n) break;
        std::size_t least = first;
        if (first + kArity <= n) {
          // All four children: the least of two pairs, without the loop's branches (the first of
          // equal keys as the loop picks it; equal keys are the same entry anyway).
          const std::uint64_t* c = heap_.data() + first;
          const std::size_t a = c[1] < c[0] ? 1 : 0, b = c[3] < c[2] ? 3 : 2;
          least = first + (c[b] < c[a] ? b : a);
        } else {
          for (std::size_t c = first + 1; c < n; ++c)
            if (heap_[c] < heap_[least]) least = c;
        }
        if (heap_[least] >= last) break;
        heap_[i] = heap_[least];
        i = least;
      }
      heap_[i] = last;
    }
    const std::uint32_t bits = static_cast<std::uint32_t>(top >> 32);
    std::memcpy(&priority, &bits, sizeof priority);
    return static_cast<int>(top & 0xffffffffu);
  }

 private:
  static constexpr std::size_t kArity = 4;
  static_assert(kArity == 4, "pop() compares the four children of an entry written out");
  std::vector<std::uint64_t>& heap_;
};

// The octile distance between two cells: the grid searches' heuristic (8-connected, diagonal √2).
inline float octileDistance(int x, int y, int gx, int gy) {
  const double dx = std::abs(x - gx), dy = std::abs(y - gy);
  return static_cast<float>(std::max(dx, dy) + (M_SQRT2 - 1.0) * std::min(dx, dy));
}

}  // namespace mapstation::planning
