#pragma once
// Settings of the multiview NDT refinement (refinePoses in multiview_ndt.hpp).
#include <string>

namespace mapstation::refine {

struct RefineOptions {
  // Edge of the cubic buckets (metres). Each bucket's points give a mean and a covariance; every
  // point is then pulled towards its bucket's mean, weighted by the inverse covariance (eq. 10),
  // so on a wall the pull is along the normal only. 0.3 m keeps walls planar inside a bucket.
  double bucket_size = 0.3;
  // Buckets are built one spatial partition (a cube of this edge) at a time, so the per-bucket
  // bookkeeping never covers more than one partition per thread. Rounded to a whole number of
  // buckets; at most 100 buckets per edge.
  double partition_size = 5.0;
  // A bucket needs this many points for a covariance worth inverting (3 points span a plane only).
  int min_points_per_bucket = 5;
  // A bucket seen by one scan only pulls that scan to its own centroid: no information about the
  // relative poses, just stiffness. Two or more scans are needed for a term.
  int min_scans_per_bucket = 2;
  // Covariance regularization: eigenvalues are raised to at least ratio * largest eigenvalue and
  // to min_variance (m^2), so thin planes get a large but finite weight along their normal.
  double eigenvalue_ratio = 0.01;
  double min_variance = 1e-6;
  // Cauchy kernel on the squared Mahalanobis distance of each point (0 = plain least squares).
  // Points on moving objects or clutter then lose weight instead of dragging the poses.
  double cauchy_scale = 0.0;
  // Outer iterations; each rebuilds the buckets from the current poses and makes one LM step.
  int max_iterations = 30;
  // Levenberg-Marquardt: damping lambda * diag(H); a step that raises the cost is retried with
  // lambda * 10 up to max_lambda_retries times, an accepted one divides lambda by 10.
  double initial_lambda = 1e-4;
  int max_lambda_retries = 6;
  // Converged when no scan moves more than these in one iteration (metres, radians): 0.1 mm and
  // 0.0006 degrees, far below what a map can show. Smaller values only chase points that hop
  // between buckets.
  double convergence_translation = 1e-4;
  double convergence_rotation = 1e-5;
  // Worker threads (TBB); 0 = all cores, 1 = the serial reference path. Results are identical
  // for every thread count: sums are reduced in a fixed order.
  int threads = 0;

  std::string validate() const;  // empty when valid, else "<field> must ..."
};

}  // namespace mapstation::refine
