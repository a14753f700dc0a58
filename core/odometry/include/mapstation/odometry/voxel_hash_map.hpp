#pragma once
// The odometry's local map: world points bucketed in a hash of cubic voxels, each voxel holding at
// most a fixed number of points, and voxels far from the robot dropped so memory stays flat.
// Nearest neighbours are searched in the 3x3x3 voxels around the query.
#include <Eigen/Core>
#include <cstddef>
#include <memory>
#include <vector>

namespace mapstation::odometry {

class VoxelHashMap {
 public:
  // Largest k that nearestNeighbours() accepts (the plane fits need far fewer).
  static constexpr int kMaxNeighbours = 32;

  // voxel_size > 0 (metres), max_points_per_voxel >= 1; throws std::invalid_argument otherwise.
  VoxelHashMap(double voxel_size, int max_points_per_voxel);
  ~VoxelHashMap();
  VoxelHashMap(VoxelHashMap&&) noexcept;
  VoxelHashMap& operator=(VoxelHashMap&&) noexcept;
  VoxelHashMap(const VoxelHashMap&) = delete;
  VoxelHashMap& operator=(const VoxelHashMap&) = delete;

  // Adds world points. A point is skipped when its voxel is full, or when it lies closer than
  // voxelSize() / sqrt(maxPointsPerVoxel()) to a point already there: a surface crossing a voxel
  // then ends up evenly sampled instead of saturated by the first scans that saw it.
  // Non-finite points are ignored. Returns how many points were stored.
  std::size_t insert(const std::vector<Eigen::Vector3d>& world_points);

  // Drops every voxel whose first point is farther than `radius` from `origin`; returns how many.
  std::size_t removeFarFrom(const Eigen::Vector3d& origin, double radius);

  // Up to k (1..kMaxNeighbours) map points nearest to `query` among the 27 voxels around it and
  // within `max_distance`, nearest first, written to `points` / `squared_distances` (arrays of at
  // least k). Returns how many were found.
  int nearestNeighbours(const Eigen::Vector3d& query, int k, double max_distance, Eigen::Vector3d* points,
                        double* squared_distances) const;

  void clear();
  bool empty() const { return voxelCount() == 0; }
  std::size_t voxelCount() const;
  std::size_t pointCount() const;
  double voxelSize() const;
  int maxPointsPerVoxel() const;
  // Every stored point (for views and tests; copies).
  std::vector<Eigen::Vector3d> points() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mapstation::odometry
