#pragma once
// Human and machine renderings of an EvaluationResult: an aligned text table for the terminal
// and a JSON document for scripts and CI (written by the caller, e.g. `mapstation eval --json`).
#include <string>

#include "mapstation/evaluation/trajectory_evaluation.hpp"

namespace mapstation::evaluation {

// Multi-line table: pairs, alignment, then one row per metric (rmse, mean, median, max) and the
// KITTI drift per segment length; ends with a newline.
std::string formatEvaluationTable(const EvaluationResult& result);

// {"ate_rmse_m", "ate": {...}, "rpe": {"delta", "delta_unit", "trans_rmse_m", "rot_rmse_deg", ...},
//  "kitti": {"t_rel_pct", "r_rel_deg_per_100m", ...}, "alignment": {...}, ...}. "rpe" and "kitti"
// are present only when available; "rpe_unavailable" / "kitti_unavailable" then say why.
std::string evaluationJson(const EvaluationResult& result);

}  // namespace mapstation::evaluation
