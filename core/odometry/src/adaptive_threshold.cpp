#include "mapstation/odometry/adaptive_threshold.hpp"

#include <algorithm>
#include <cmath>

namespace mapstation::odometry {

AdaptiveThreshold::AdaptiveThreshold(AdaptiveThresholdOptions options) : options_(options) {}

double AdaptiveThreshold::displacementAtRange(const geometry::Pose3& delta) const {
  const double theta = geometry::rotationAngle(delta.linear());
  return delta.translation().norm() + 2.0 * options_.max_range * std::sin(0.5 * theta);
}

void AdaptiveThreshold::update(const geometry::Pose3& model_deviation, const geometry::Pose3& motion) {
  if (displacementAtRange(motion) < options_.min_motion) return;
  const double e = displacementAtRange(model_deviation);
  sum_squared_ += e * e;
  ++samples_;
}

double AdaptiveThreshold::sigma() const {
  const double raw = samples_ == 0 ? options_.initial_threshold / 3.0 : std::sqrt(sum_squared_ / samples_);
  return std::clamp(raw, options_.min_threshold / 3.0, std::max(options_.min_threshold, options_.max_threshold) / 3.0);
}

}  // namespace mapstation::odometry
