#pragma once
// Absolute trajectory error (ATE / evo's APE): per associated pose, how far the aligned estimate
// is from the reference. The translation part is the usual headline number (evo_ape -a).
#include <vector>

#include "mapstation/evaluation/error_statistics.hpp"
#include "mapstation/geometry/trajectory.hpp"

namespace mapstation::evaluation {

struct AbsoluteErrorResult {
  ErrorStatistics translation_m;  // |t_reference - t_estimate|, metres
  ErrorStatistics rotation_deg;   // angle of R_reference^T R_estimate, degrees
  std::vector<double> translation_errors_m;  // one per pose pair, for plots
  std::vector<double> rotation_errors_deg;
};

// `estimate` must already be associated with (same size as) `reference` and aligned to it.
// Throws EvaluationError when the sizes differ or are zero.
AbsoluteErrorResult absoluteError(const geometry::Trajectory& reference,
                                  const geometry::Trajectory& aligned_estimate);

}  // namespace mapstation::evaluation
