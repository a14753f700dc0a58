#pragma once
// The front door: associate, align, then ATE, RPE and KITTI drift in one call, on trajectory
// values (files are read by the caller), so odometry, pose-graph and refinement results are
// scored in-process against simulator ground truth exactly as `mapstation eval` scores files.
#include <cstddef>
#include <string>

#include "mapstation/evaluation/absolute_error.hpp"
#include "mapstation/evaluation/alignment.hpp"
#include "mapstation/evaluation/association.hpp"
#include "mapstation/evaluation/kitti_drift.hpp"
#include "mapstation/evaluation/relative_error.hpp"

namespace mapstation::evaluation {

struct EvaluationOptions {
  AssociationOptions association;  // by timestamp by default; ByIndex for KITTI files
  // evo_ape -a by default; Sim3 for monocular estimates, None when both share the start frame.
  AlignmentMode alignment = AlignmentMode::SE3;
  RelativeErrorOptions rpe;
  // KITTI drift is computed whenever the reference path is long enough; false skips it.
  bool compute_kitti_drift = true;
  KittiDriftOptions kitti;

  // Empty when valid, otherwise the first problem found.
  std::string validate() const;
};

struct EvaluationResult {
  std::size_t reference_poses = 0;   // input sizes
  std::size_t estimate_poses = 0;
  std::size_t associated_pairs = 0;
  AssociationMethod association_method = AssociationMethod::ByTimestamp;
  double max_time_difference_s = 0.0;  // largest |dt| among associated pairs
  double reference_path_length_m = 0.0;  // over the associated reference poses
  Alignment alignment;  // applied to the estimate before every metric
  AbsoluteErrorResult ate;
  // RPE and KITTI drift on the aligned estimate: for SE3 this equals the unaligned numbers (both
  // are invariant to a rigid change of frame); for Sim3 it corrects the scale first.
  RelativeErrorResult rpe;  // rpe.available() is false when the path is shorter than delta
  KittiDriftResult kitti;   // kitti.available is false when skipped or the path is too short

  // One line, e.g. "ATE 1.3034 m (se3, 4541 pairs), RPE(10 m) 0.2181 m / 0.10 deg, KITTI 0.70 % ...".
  std::string summary() const;
};

// Throws EvaluationError for invalid options, empty inputs, non-finite or invalid poses, count
// mismatches (by index), no timestamp match, or fewer than 3 pairs to align (SE3/Sim3).
EvaluationResult evaluateTrajectory(const geometry::Trajectory& reference,
                                    const geometry::Trajectory& estimate,
                                    const EvaluationOptions& options = {});

}  // namespace mapstation::evaluation
