#include "sweep_fractions.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mapstation::pipeline {

bool sweepFollows(const session::Scan& scan, const session::Scan* previous) {
  const bool timed = std::isfinite(scan.t_begin) && std::isfinite(scan.t_end) && scan.t_end > scan.t_begin;
  return timed && previous && std::isfinite(previous->t_end) &&
         std::abs(previous->t_end - scan.t_begin) <= 0.5 * (scan.t_end - scan.t_begin);
}

std::vector<float> sweepFractions(const session::Scan& scan, const session::Scan* previous,
                                  const geometry::PointCloud& cloud) {
  if (!sweepFollows(scan, previous) || !cloud.hasTime()) return {};
  double first = std::numeric_limits<double>::infinity();
  for (double t : cloud.time) {
    if (std::isfinite(t)) first = std::min(first, t);
  }
  if (!std::isfinite(first)) return {};
  const double duration = scan.t_end - scan.t_begin;
  std::vector<float> fraction(cloud.time.size());
  for (std::size_t i = 0; i < cloud.time.size(); ++i) fraction[i] = static_cast<float>((cloud.time[i] - first) / duration);
  return fraction;
}

}  // namespace mapstation::pipeline
