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

}  // namespace mapstation::planning
