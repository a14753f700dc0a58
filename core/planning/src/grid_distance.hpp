#pragma once
// Exact Euclidean distance transform and 4-connected components of a Mask, computed on the calling
// thread. OpenCV's distanceTransform and connectedComponents spread over worker threads
// (parallel_for_), whose CPU the plan's cpu_s (thread CPU) did not count; the plan is measured on
// one thread, so the front end runs here, single-threaded and with integer arithmetic (the same
// result on any machine).
#include <cstdint>
#include <vector>

#include "mapstation/planning/configuration_space.hpp"

namespace mapstation::planning {

struct DistanceField {
  int width = 0, height = 0;
  // Per cell: the distance (cells) from its centre to the nearest centre of a zero cell of the
  // mask, cells outside the grid counting as zero cells (a one-cell border), 0 on zero cells,
  // +inf where there is none: the float square root of the exact integer squared distance, what
  // cv::DIST_MASK_PRECISE gives.
  std::vector<float> dist;
  float distance(std::size_t i) const { return dist[i]; }
};

// `nonzero` counts as the region (free); with `outside_is_zero` false the grid's outside is not an
// obstacle (a mask without any zero cell then gets +inf everywhere).
DistanceField exactDistance(const Mask& nonzero, bool outside_is_zero = true);

struct Components {
  std::vector<std::int32_t> label;  // per cell: 0 outside the mask, else 1.. in raster order of first cell
  std::vector<std::size_t> area;    // per label (index 0 unused)
};
// 4-connected components of the nonzero cells, numbered in the raster order (row 0 first) of
// their first cell, as cv::connectedComponents numbers them.
Components components4(const Mask& m);

// The 4-connected component of the nonzero cells of `m` that holds `seed` (a nonzero cell), by a
// depth-first fill: `claim(j)` marks cell j and says whether it was unmarked (only then is it
// filled from); the seed is claimed first. Returns the component's cell count. `stack` is scratch.
template <class Claim>
std::size_t floodFill4(const Mask& m, std::size_t seed, std::vector<std::int32_t>& stack, Claim claim) {
  const int w = m.width, h = m.height;
  std::size_t area = 0;
  claim(seed);
  stack.assign(1, static_cast<std::int32_t>(seed));
  while (!stack.empty()) {
    const std::int32_t i = stack.back();
    stack.pop_back();
    ++area;
    const int x = i % w, y = i / w;
    const auto visit = [&](std::int32_t j) {
      if (m.v[j] && claim(static_cast<std::size_t>(j))) stack.push_back(j);
    };
    if (x > 0) visit(i - 1);
    if (x + 1 < w) visit(i + 1);
    if (y > 0) visit(i - w);
    if (y + 1 < h) visit(i + w);
  }
  return area;
}

}  // namespace mapstation::planning
