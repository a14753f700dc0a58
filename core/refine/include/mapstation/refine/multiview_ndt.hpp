#pragma once
// Multiview NDT refinement: every scan pose at once, so that the map made of all scans becomes
// as sharp as it can. Each outer iteration
//   1. moves all points into the world by the current poses and builds the buckets
//      (bucket_grid.hpp: mean and regularized covariance Sigma per cube, from two or more scans),
//   2. adds one term per point, e = T_i p - mu_b with weight W = Sigma_b^-1 (eq. 10 with
//      W = Sigma^-1), optionally under a Cauchy kernel,
//   3. adds the relative-pose priors (relative_pose_residual.hpp) that keep the odometry shape
//      where the map says little (corridors), plus accepted loop closures,
//   4. makes one Levenberg-Marquardt step over the 6 DoF of every pose (sparse Cholesky), then
//      moves the whole map rigidly so the fixed scan keeps its pose (the gauge: without it the
//      map as a whole could slide).
// The normal equations of the points are accumulated per scan in parallel (TBB) and reduced in
// scan order, so the result does not depend on the thread count.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "mapstation/common/progress.hpp"
#include "mapstation/common/run_summary.hpp"
#include "mapstation/geometry/se3.hpp"
#include "mapstation/refine/refine_options.hpp"

namespace mapstation::refine {

using geometry::Matrix6d;
using geometry::Pose3;

// A relative-pose measurement between scans `from` and `to` (indices into the problem's scans):
// measurement = T_from^-1 T_to, information over (x, y, z, rx, ry, rz).
struct RelativePosePrior {
  std::size_t from = 0, to = 0;
  Pose3 measurement = Pose3::Identity();
  Matrix6d information = Matrix6d::Identity();
};

struct RefineProblem {
  std::vector<std::vector<Eigen::Vector3d>> scans;  // points in each scan's own frame (deskewed)
  std::vector<Pose3> poses;                         // T_world_scan, the starting guess
  std::vector<RelativePosePrior> priors;
  std::size_t fixed_scan = 0;                       // this pose does not move
};

struct RefineIteration {
  int iteration = 0;           // 1-based
  int max_iterations = 0;
  double cost_before = 0.0;    // with this iteration's buckets, at the poses it started from
  double cost_after = 0.0;     // same buckets, after the step (== cost_before when none was taken)
  double lambda = 0.0;         // damping of the accepted (or last tried) step
  bool accepted = false;
  std::size_t buckets = 0;     // Gaussians used
  std::size_t points = 0;      // points with a term
  double max_translation_step = 0.0;  // metres, over the scans
  double max_rotation_step = 0.0;     // radians
  double seconds = 0.0;
};

enum class RefineTermination { NotRun, Converged, NoDecrease, MaxIterations, Cancelled, NoTerms };
const char* refineTerminationName(RefineTermination termination);

struct RefineResult {
  std::vector<Pose3> poses;
  bool converged = false;     // the steps became negligible, or no step lowered the cost further
  int iterations = 0;         // outer iterations run
  int max_iterations = 0;     // given (options.max_iterations)
  // Costs are sums of squared Mahalanobis distances plus the priors' r^T Omega r. Each iteration
  // has its own buckets, so only before/after of the same iteration compare exactly.
  double initial_cost = 0.0;  // first iteration, before its step
  double final_cost = 0.0;    // last iteration, after its step
  RefineTermination termination = RefineTermination::NotRun;
  std::string message = "refinePoses was not called";
  std::vector<RefineIteration> history;
  std::size_t total_points = 0;
  std::size_t partitions = 0;      // of the last iteration
  // Wall time per phase (summed over iterations) and in all.
  double seconds_buckets = 0.0, seconds_linearize = 0.0, seconds_solve = 0.0, seconds_evaluate = 0.0;
  double seconds_total = 0.0;
  int threads_given = 0, threads_used = 0;

  std::string summary() const;  // one line
  // The shared vocabulary (NoDecrease counts as converged, NoTerms as failed).
  common::RunSummary run() const;
};

// Throws std::invalid_argument for invalid options ("refine option <field> ...") or an
// inconsistent problem (pose count, prior indices, fixed scan, non-finite values).
// `progress` (optional) gets every outer iteration as a common::Iteration (solver "refine",
// cost = cost_after, step_size = max_translation_step); its answer Abort stops the run
// (termination Cancelled, the poses are those reached so far; the default Progress::iteration
// answers so when cancelled()), TerminateSuccessfully ends it as Converged.
RefineResult refinePoses(const RefineProblem& problem, const RefineOptions& options,
                         common::Progress* progress = nullptr);

}  // namespace mapstation::refine
