#pragma once
// Motion compensation of one LiDAR sweep from the poses at its start and end, for the steps that
// read raw scans after odometry (refine, flatten): a point measured at fraction s of the sweep was
// taken from T(s) = T_begin exp(s log(T_begin^-1 T_end)) (constant velocity over the sweep).
#include <Eigen/Core>
#include <vector>

#include "mapstation/geometry/se3.hpp"

namespace mapstation::geometry {

// The sensor poses at `steps` evenly spaced instants of the sweep (the centres of the intervals);
// a point at fraction s uses sample min(floor(s * steps), steps - 1). Sampling keeps it to one
// pose product per point; with 32 samples a point is off by at most 1/64 of the sweep's motion
// (2 mm at 1.5 m/s and 10 Hz).
std::vector<Pose3> sweepPoseSamples(const Pose3& T_world_begin, const Pose3& T_world_end, int steps = 32);
int sweepSampleIndex(double fraction, int steps);

// `points` (sensor frame, taken during the sweep) re-expressed in the sensor frame at the sweep's
// end, where the scan's pose is. `fraction[i]` in [0, 1] is point i's share of the sweep; points
// with a non-finite fraction are kept as they are. Throws std::invalid_argument when the sizes
// differ or steps < 1.
std::vector<Eigen::Vector3d> deskewToSweepEnd(const std::vector<Eigen::Vector3d>& points, const std::vector<float>& fraction,
                                              const Pose3& T_world_begin, const Pose3& T_world_end, int steps = 32);

}  // namespace mapstation::geometry
