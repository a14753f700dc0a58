#pragma once
// Distance travelled along a trajectory, the yardstick of the relative metrics (RPE in metres,
// KITTI drift segments).
#include <vector>

#include "mapstation/geometry/trajectory.hpp"

namespace mapstation::evaluation {

// distances[i] = sum of |p_k - p_(k-1)| for k = 1..i (so distances[0] = 0), metres.
std::vector<double> cumulativePathLength(const geometry::Trajectory& trajectory);
// Total path length (0 for fewer than two poses).
double pathLength(const geometry::Trajectory& trajectory);

}  // namespace mapstation::evaluation
