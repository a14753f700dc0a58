#pragma once
// The buckets of multiview NDT: all scans' points in the world frame are cut into cubes of
// `bucket_size`; each cube with enough points from enough scans becomes a Gaussian (mean and
// regularized inverse covariance). The cubes are gathered one spatial partition at a time (in
// parallel over partitions), so the per-cube sums never cover more than one partition per worker.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "mapstation/geometry/se3.hpp"
#include "mapstation/refine/refine_options.hpp"

namespace mapstation::refine {

struct BucketGaussian {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  Eigen::Matrix3d information = Eigen::Matrix3d::Zero();  // regularized covariance, inverted
  std::uint32_t points = 0;
  std::uint32_t scans = 0;  // distinct scans with points in the bucket (capped at 2: "two or more")
};

// Sample covariance eigenvalues clamped from below (ratio of the largest, and an absolute floor),
// then inverted. False when the covariance is not finite or has no positive eigenvalue.
bool regularizedInformation(const Eigen::Matrix3d& covariance, double eigenvalue_ratio, double min_variance,
                            Eigen::Matrix3d& information);

struct BucketGrid {
  std::vector<BucketGaussian> gaussians;
  // assignment[scan][point]: index into gaussians, or -1 when the point's bucket is not used.
  std::vector<std::vector<std::int32_t>> assignment;
  std::size_t partitions = 0;
  std::size_t occupied_buckets = 0;  // cubes with any point
  std::size_t assigned_points = 0;
};

// `world[scan][point]`: the points already moved into the world frame. Options used:
// bucket_size, partition_size, min_points_per_bucket, min_scans_per_bucket, eigenvalue_ratio,
// min_variance. Run inside the caller's TBB arena.
BucketGrid buildBucketGrid(const std::vector<std::vector<Eigen::Vector3d>>& world, const RefineOptions& options);

// The same for `scans[scan][point]` in each scan's own frame, moved by `poses[scan]` (T_world_scan)
// as they are read: no world-frame copy of the points is kept (a 10-minute session has ~10^8 of
// them). Gives exactly what the world-frame version gives for the moved points.
BucketGrid buildBucketGrid(const std::vector<std::vector<Eigen::Vector3d>>& scans,
                           const std::vector<geometry::Pose3>& poses, const RefineOptions& options);

}  // namespace mapstation::refine
