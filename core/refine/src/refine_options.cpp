#include "mapstation/refine/refine_options.hpp"

#include <cmath>

namespace mapstation::refine {
namespace {

bool positive(double v) { return std::isfinite(v) && v > 0.0; }

}  // namespace

std::string RefineOptions::validate() const {
  if (!positive(bucket_size)) return "bucket_size must be a positive number of metres";
  if (!positive(partition_size) || partition_size < bucket_size) {
    return "partition_size must be a number of metres >= bucket_size";
  }
  if (partition_size / bucket_size > 100.0) return "partition_size must be at most 100 * bucket_size";
  if (min_points_per_bucket < 4) return "min_points_per_bucket must be at least 4 (a covariance needs volume)";
  if (min_scans_per_bucket < 1) return "min_scans_per_bucket must be at least 1";
  if (!std::isfinite(eigenvalue_ratio) || eigenvalue_ratio < 0.0 || eigenvalue_ratio > 1.0) {
    return "eigenvalue_ratio must be in [0, 1]";
  }
  if (!std::isfinite(min_variance) || min_variance < 0.0) return "min_variance must be >= 0";
  if (eigenvalue_ratio == 0.0 && min_variance == 0.0) {
    return "eigenvalue_ratio and min_variance cannot both be 0 (a flat bucket would get infinite weight)";
  }
  if (!std::isfinite(cauchy_scale) || cauchy_scale < 0.0) return "cauchy_scale must be >= 0 (0 = no kernel)";
  if (max_iterations < 1) return "max_iterations must be at least 1";
  if (!positive(initial_lambda)) return "initial_lambda must be > 0";
  if (max_lambda_retries < 0) return "max_lambda_retries must be >= 0";
  if (!std::isfinite(convergence_translation) || convergence_translation < 0.0) {
    return "convergence_translation must be >= 0";
  }
  if (!std::isfinite(convergence_rotation) || convergence_rotation < 0.0) return "convergence_rotation must be >= 0";
  if (threads < 0) return "threads must be >= 0 (0 = all cores)";
  return {};
}

}  // namespace mapstation::refine
