#include "mapstation/simulation/drifted_odometry.hpp"

#include <cmath>
#include <stdexcept>

#include "mapstation/geometry/se3.hpp"
#include "mapstation/simulation/random.hpp"

namespace mapstation::simulation {

std::string DriftedOdometryOptions::validate() const {
  const auto bad = [](double v) { return !std::isfinite(v) || v < 0.0; };
  if (bad(scale)) return "drift scale must be a finite number >= 0";
  if (bad(heading_per_sqrt_metre)) return "drift heading_per_sqrt_metre must be a finite number >= 0";
  if (bad(tilt_per_sqrt_metre)) return "drift tilt_per_sqrt_metre must be a finite number >= 0";
  if (bad(translation_per_sqrt_metre)) return "drift translation_per_sqrt_metre must be a finite number >= 0";
  return "";
}

geometry::Trajectory driftedTrajectory(const geometry::Trajectory& truth, const DriftedOdometryOptions& options) {
  if (const std::string problem = options.validate(); !problem.empty()) throw std::invalid_argument(problem);
  geometry::Trajectory out;
  out.reserve(truth.size());
  if (truth.empty()) return out;
  Random random(streamSeed(options.seed, kStreamDrift, 0));
  out.push_back(truth.front());
  geometry::Pose3 drifted = truth.front().pose;
  for (std::size_t i = 1; i < truth.size(); ++i) {
    const geometry::Pose3 step = geometry::relativePose(truth[i - 1].pose, truth[i].pose);
    // Variance proportional to the distance of the step: a random walk along the path.
    const double root_d = std::sqrt(step.translation().norm());
    const double t = options.scale * options.translation_per_sqrt_metre * root_d;
    const double tilt = options.scale * options.tilt_per_sqrt_metre * root_d;
    const double heading = options.scale * options.heading_per_sqrt_metre * root_d;
    geometry::Vector6d xi;
    // Drawn in a fixed order so the result depends on the seed only.
    xi(0) = t * random.gaussian();
    xi(1) = t * random.gaussian();
    xi(2) = t * random.gaussian();
    xi(3) = tilt * random.gaussian();
    xi(4) = tilt * random.gaussian();
    xi(5) = heading * random.gaussian();
    drifted = drifted * step * geometry::se3Exp(xi);
    out.push_back({truth[i].t, drifted});
  }
  return out;
}

}  // namespace mapstation::simulation
