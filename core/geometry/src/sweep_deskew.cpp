#include "mapstation/geometry/sweep_deskew.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace mapstation::geometry {

std::vector<Pose3> sweepPoseSamples(const Pose3& T_world_begin, const Pose3& T_world_end, int steps) {
  if (steps < 1) throw std::invalid_argument("sweepPoseSamples: steps must be at least 1");
  const Vector6d xi = se3Log(relativePose(T_world_begin, T_world_end));
  std::vector<Pose3> samples;
  samples.reserve(static_cast<std::size_t>(steps));
  for (int k = 0; k < steps; ++k) samples.push_back(T_world_begin * se3Exp(xi * ((k + 0.5) / steps)));
  return samples;
}

int sweepSampleIndex(double fraction, int steps) {
  return std::clamp(static_cast<int>(std::floor(fraction * steps)), 0, steps - 1);
}

std::vector<Eigen::Vector3d> deskewToSweepEnd(const std::vector<Eigen::Vector3d>& points, const std::vector<float>& fraction,
                                              const Pose3& T_world_begin, const Pose3& T_world_end, int steps) {
  if (fraction.size() != points.size()) {
    throw std::invalid_argument("deskewToSweepEnd: " + std::to_string(fraction.size()) + " fractions for " +
                                std::to_string(points.size()) + " points");
  }
  // Each sample taken into the end frame once: T_end^-1 T(s).
  std::vector<Pose3> to_end = sweepPoseSamples(T_world_begin, T_world_end, steps);
  const Pose3 end_inverse = T_world_end.inverse();
  for (Pose3& T : to_end) T = end_inverse * T;
  std::vector<Eigen::Vector3d> out(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    out[i] = std::isfinite(fraction[i]) ? Eigen::Vector3d(to_end[sweepSampleIndex(fraction[i], steps)] * points[i]) : points[i];
  }
  return out;
}

}  // namespace mapstation::geometry
