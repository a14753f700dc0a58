#pragma once
// Synthetic ground-truth paths for the evaluation tests: a 3D curve with turns and height changes
// (so alignment is well determined) and a straight line (for exact drift figures).
#include <cmath>
#include <random>

#include "mapstation/geometry/trajectory.hpp"

namespace mapstation::evaluation::test {

// `count` poses, 10 Hz, ~1 m apart along a winding path that climbs and descends; the heading
// follows the path.
inline geometry::Trajectory windingTrajectory(std::size_t count) {
  geometry::Trajectory t;
  for (std::size_t i = 0; i < count; ++i) {
    const double s = static_cast<double>(i);
    geometry::StampedPose p;
    p.t = 1000.0 + 0.1 * s;
    const double yaw = 0.8 * std::sin(0.05 * s);
    const double pitch = 0.1 * std::cos(0.03 * s);
    p.pose = geometry::poseFromTaitBryan(
        Eigen::Vector3d(20.0 * std::sin(0.05 * s) + s, 15.0 * std::cos(0.04 * s), 3.0 * std::sin(0.02 * s)),
        geometry::TaitBryan{0.05 * std::sin(0.1 * s), pitch, yaw});
    t.push_back(p);
  }
  return t;
}

// Poses every `step` metres along +x with identity rotation, 10 Hz.
inline geometry::Trajectory straightLine(std::size_t count, double step) {
  geometry::Trajectory t;
  for (std::size_t i = 0; i < count; ++i) {
    geometry::StampedPose p;
    p.t = 0.1 * static_cast<double>(i);
    p.pose.translation() = Eigen::Vector3d(step * static_cast<double>(i), 0.0, 0.0);
    t.push_back(p);
  }
  return t;
}

// Applies p -> scale * R * p + t to every pose (R also to the orientations): what a different
// world frame and unit do to an otherwise perfect estimate.
inline geometry::Trajectory transformed(const geometry::Trajectory& in, const geometry::Pose3& T,
                                        double scale) {
  geometry::Trajectory out = in;
  for (auto& p : out) {
    const Eigen::Vector3d position = scale * (T.linear() * p.pose.translation()) + T.translation();
    p.pose.linear() = T.linear() * p.pose.linear();
    p.pose.translation() = position;
  }
  return out;
}

inline geometry::Pose3 someRigidTransform() {
  return geometry::poseFromRodrigues(Eigen::Vector3d(12.0, -7.5, 3.25), Eigen::Vector3d(0.3, -0.5, 1.9));
}

}  // namespace mapstation::evaluation::test
