#include "mapstation/evaluation/trajectory_evaluation.hpp"

#include <cstdio>

#include "mapstation/evaluation/evaluation_error.hpp"
#include "mapstation/evaluation/path_length.hpp"

namespace mapstation::evaluation {

std::string EvaluationOptions::validate() const {
  if (std::string p = association.validate(); !p.empty()) return "association: " + p;
  if (std::string p = rpe.validate(); !p.empty()) return "rpe: " + p;
  if (compute_kitti_drift) {
    if (std::string p = kitti.validate(); !p.empty()) return "kitti: " + p;
  }
  return {};
}

std::string EvaluationResult::summary() const {
  char buffer[512];
  int n = std::snprintf(buffer, sizeof buffer, "ATE %.4f m (%s, %zu pairs)", ate.translation_m.rmse,
                        alignmentModeName(alignment.mode), associated_pairs);
  std::string s(buffer, static_cast<std::size_t>(n));
  if (rpe.available()) {
    n = std::snprintf(buffer, sizeof buffer, ", RPE(%g %s) %.4f m / %.3f deg", rpe.options.delta,
                      deltaUnitName(rpe.options.unit), rpe.translation_m.rmse, rpe.rotation_deg.rmse);
  } else {
    n = std::snprintf(buffer, sizeof buffer, ", RPE(%g %s) n/a", rpe.options.delta,
                      deltaUnitName(rpe.options.unit));
  }
  s.append(buffer, static_cast<std::size_t>(n));
  if (kitti.available) {
    n = std::snprintf(buffer, sizeof buffer, ", KITTI %.4f %% / %.4f deg/100m", kitti.t_rel_pct,
                      kitti.r_rel_deg_per_100m);
  } else {
    n = std::snprintf(buffer, sizeof buffer, ", KITTI n/a");
  }
  s.append(buffer, static_cast<std::size_t>(n));
  return s;
}

EvaluationResult evaluateTrajectory(const geometry::Trajectory& reference,
                                    const geometry::Trajectory& estimate,
                                    const EvaluationOptions& options) {
  if (const std::string problem = options.validate(); !problem.empty()) {
    throw EvaluationError("invalid evaluation options: " + problem);
  }
  // NaN poses are errors, not something to skip: they mean the producer is broken.
  checkPosesValid(reference, "reference");
  checkPosesValid(estimate, "estimate");

  EvaluationResult r;
  r.reference_poses = reference.size();
  r.estimate_poses = estimate.size();
  r.association_method = options.association.method;

  // 1. Pair the poses.
  const Association pairs = associate(reference, estimate, options.association);
  r.associated_pairs = pairs.size();
  r.max_time_difference_s = pairs.max_time_difference_s;
  r.reference_path_length_m = pathLength(pairs.reference);

  // 2. Align the estimate onto the reference. Fewer than 3 pairs always fit exactly, which would
  // report a meaningless zero error.
  if (options.alignment != AlignmentMode::None && pairs.size() < 3) {
    throw EvaluationError("alignment (" + std::string(alignmentModeName(options.alignment)) +
                          ") needs at least 3 associated poses, got " + std::to_string(pairs.size()));
  }
  r.alignment = alignTrajectory(pairs.reference, pairs.estimate, options.alignment);
  const geometry::Trajectory aligned = r.alignment.apply(pairs.estimate);

  // 3. The metrics.
  r.ate = absoluteError(pairs.reference, aligned);
  r.rpe = relativeError(pairs.reference, aligned, options.rpe);
  if (options.compute_kitti_drift) {
    // Relative motions do not change under SE(3) alignment, so this is the devkit's number; with
    // an explicit --align sim3 (monocular estimates) the drift is measured after scale correction.
    r.kitti = kittiDrift(pairs.reference, aligned, options.kitti);
  } else {
    r.kitti.message = "KITTI drift not requested";
    r.kitti.reference_path_length_m = r.reference_path_length_m;
  }
  return r;
}

}  // namespace mapstation::evaluation
