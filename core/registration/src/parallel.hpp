#pragma once
// Private helper: parallel loops and reductions whose result does not depend on the thread count.
// Work is cut into chunks of a fixed size (not a size derived from the threads); each chunk is
// reduced on its own and the chunk results are added in chunk order. So 1 and N threads perform
// exactly the same floating-point operations in the same order: identical results, bit for bit.
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <cstddef>
#include <optional>
#include <vector>

#include "mapstation/geometry/normal_equations.hpp"

namespace mapstation::registration::detail {

class Parallel {
 public:
  // threads: 0 = every core. The arena is local, so the count never leaks into the process.
  explicit Parallel(int threads);
  int threads() const { return threads_; }

  // body(begin, end) over [0, n) in pieces of at most `grain`.
  template <typename Body>
  void forRange(std::size_t n, std::size_t grain, const Body& body) {
    if (!arena_ || n <= grain) {
      if (n) body(std::size_t{0}, n);
      return;
    }
    arena_->execute([&] {
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, grain),
                        [&](const tbb::blocked_range<std::size_t>& r) { body(r.begin(), r.end()); });
    });
  }

  // Each chunk [c * chunk, min(n, (c + 1) * chunk)) is accumulated by body(begin, end, T&) into a
  // value-initialized T; the chunk values are then combined with += in chunk order.
  template <typename T, typename Body>
  T reduce(std::size_t n, std::size_t chunk, const Body& body) {
    return geometry::sumInFixedBlocks<T>(
        n, chunk,
        [&](std::size_t chunks, const auto& job) {
          forRange(chunks, 1, [&](std::size_t first, std::size_t last) {
            for (std::size_t c = first; c < last; ++c) job(c);
          });
        },
        body);
  }

 private:
  int threads_ = 1;
  std::optional<tbb::task_arena> arena_;
};

}  // namespace mapstation::registration::detail
