#pragma once
// What a registration says about its work (every method returns it): the pose, how it stopped, a
// fitness the operator can judge and the information matrix for a pose-graph edge.
#include <string>

#include "mapstation/common/run_summary.hpp"
#include "mapstation/geometry/se3.hpp"

namespace mapstation::registration {

enum class RegistrationStatus {
  NotRun,                 // the default: nothing was computed
  Converged,              // the update fell below the tolerances
  MaxIterations,          // stopped at the iteration limit; the pose is the last iterate
  EmptyInput,             // the source or the target has no points
  TooFewPoints,           // fewer than min_points after preprocessing
  Degenerate,             // a single plane (or line): some of the six degrees of freedom are unobservable
  TooFewCorrespondences,  // the clouds barely overlap at the pose (or the guess is far off)
  NumericalFailure,       // singular normal equations or a non-finite update
  InvalidOptions,         // options.validate() failed; message names the field
};
const char* registrationStatusName(RegistrationStatus status);  // "converged", "degenerate", ...

struct RegistrationResult {
  // Maps source points into the target frame (p_target = T * p_source). On failure it is the
  // initial guess, never a partial solve.
  geometry::Pose3 T_target_source = geometry::Pose3::Identity();
  RegistrationStatus status = RegistrationStatus::NotRun;
  std::string message = "registration was not run";
  int iterations = 0;  // Gauss-Newton steps over all stages / resolutions
  int max_iterations = 0;  // the budget given over all stages / resolutions (0: not run)

  std::size_t source_points = 0;  // registered (after preprocessing)
  std::size_t target_points = 0;
  // Source points with a target point within the final correspondence distance at the solution,
  // their share of the source (fitness, in [0, 1]) and the RMS of their distances (metres).
  std::size_t inliers = 0;
  double fitness = 0.0;
  double inlier_rmse = 0.0;
  double initial_cost = 0.0, final_cost = 0.0;  // mean robust cost per residual
  // J^T W J at the solution over the right perturbation (x, y, z, rx, ry, rz) of T_target_source,
  // scaled to an information matrix (see each method for the scaling).
  geometry::Matrix6d information = geometry::Matrix6d::Zero();

  int threads_given = 0;  // options.threads (0 = all cores)
  int threads_used = 1;
  double preprocessing_ms = 0.0;  // filter, downsample, trees, normals (registerClouds only)
  double registration_ms = 0.0;   // the solve itself
  std::string method;             // "icp", "plane-icp", "ndt"

  // True for Converged and MaxIterations: the pose is a solve result.
  bool usable() const { return status == RegistrationStatus::Converged || status == RegistrationStatus::MaxIterations; }
  bool converged() const { return status == RegistrationStatus::Converged; }
  std::string summary() const;  // one line
  // The shared vocabulary: MaxIterations is Stopped, every other status but these and NotRun is
  // Failed; seconds are preprocessing + registration.
  common::RunSummary run() const;
};

}  // namespace mapstation::registration
