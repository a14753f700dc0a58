#include "mapstation/evaluation/absolute_error.hpp"

#include <cmath>

#include "mapstation/evaluation/evaluation_error.hpp"

namespace mapstation::evaluation {

AbsoluteErrorResult absoluteError(const geometry::Trajectory& reference,
                                  const geometry::Trajectory& aligned_estimate) {
  if (reference.size() != aligned_estimate.size()) {
    throw EvaluationError("absolute error needs associated trajectories of equal size (" +
                          std::to_string(reference.size()) + " vs " +
                          std::to_string(aligned_estimate.size()) + ")");
  }
  if (reference.empty()) throw EvaluationError("absolute error of an empty trajectory");
  AbsoluteErrorResult r;
  r.translation_errors_m.reserve(reference.size());
  r.rotation_errors_deg.reserve(reference.size());
  for (std::size_t i = 0; i < reference.size(); ++i) {
    const auto& Q = reference[i].pose;
    const auto& P = aligned_estimate[i].pose;
    r.translation_errors_m.push_back((Q.translation() - P.translation()).norm());
    const Eigen::Matrix3d rotation_error = Q.linear().transpose() * P.linear();
    r.rotation_errors_deg.push_back(geometry::rotationAngle(rotation_error) * 180.0 / M_PI);
  }
  r.translation_m = ErrorStatistics::of(r.translation_errors_m);
  r.rotation_deg = ErrorStatistics::of(r.rotation_errors_deg);
  return r;
}

}  // namespace mapstation::evaluation
