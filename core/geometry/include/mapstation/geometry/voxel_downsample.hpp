#pragma once
// The voxel downsampler: space is cut into cubes of edge `voxel_size` and every occupied cube
// yields one point, either the centroid of the points in it (intensity, time and colour averaged
// the same way) or, for the odometry, its first point. Voxels come out in the order of their first
// point, so the output is deterministic. Clouds can be added one after another, so a merged map
// of many scans is downsampled without ever holding all of their points.
#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "mapstation/geometry/point_cloud.hpp"
#include "mapstation/geometry/voxel_key.hpp"

namespace mapstation::geometry {

class VoxelAccumulator {
 public:
  // Throws std::invalid_argument unless voxel_size is finite and > 0.
  explicit VoxelAccumulator(double voxel_size);

  // Adds a cloud; its voxel is floor(coordinate / voxel_size) per axis. Points with a NaN/Inf
  // coordinate are skipped (counted). A field (intensity, time, colour) survives only if every
  // added cloud has it, as with PointCloud::append. Throws std::invalid_argument for a point so
  // far out that its voxel index leaves the int32 range.
  void add(const PointCloud& cloud);

  // Adds bare points whose voxel keys the caller computed (registration does it in parallel, with
  // voxelKeyOf's floor(p * (1 / voxel_size))); a point without a key is skipped (not counted).
  // The two rules differ only for points within an ulp of a voxel face; each caller keeps the one
  // its results were made with. Fields are dropped.
  void addKeyed(const std::vector<Eigen::Vector3d>& points, const std::vector<std::optional<VoxelKey>>& keys);

  double voxelSize() const { return voxel_size_; }
  std::size_t voxelCount() const { return voxels_.size(); }
  std::size_t pointsAdded() const { return points_added_; }
  std::size_t skippedNonFinite() const { return skipped_non_finite_; }

  // One point per voxel, in the order the voxels were first reached.
  PointCloud centroids() const;
  std::vector<Eigen::Vector3d> centroidPoints() const;

 private:
  struct Sums {
    double x = 0, y = 0, z = 0, intensity = 0, time = 0, r = 0, g = 0, b = 0;
    std::size_t count = 0;
  };
  Sums& voxel(const VoxelKey& key);

  double voxel_size_;
  VoxelIndex index_;  // voxel -> position in voxels_
  std::vector<Sums> voxels_;
  bool any_cloud_ = false;
  bool has_intensity_ = true, has_time_ = true, has_rgb_ = true;
  std::size_t points_added_ = 0, skipped_non_finite_ = 0;
};

// One-shot form of VoxelAccumulator::add and centroids().
PointCloud voxelDownsample(const PointCloud& cloud, double voxel_size);

// The odometry's thinning: one index per occupied voxel among `candidates`, the first point seen
// in each voxel (a real measured point, not a centroid, so thin structures are not smeared). The
// voxel is voxelKeyOf(p, 1 / voxel_size); candidates must be finite and well inside the int32 range.
std::vector<std::size_t> voxelFirstPoints(const std::vector<Eigen::Vector3d>& points,
                                          const std::vector<std::size_t>& candidates, double voxel_size);

}  // namespace mapstation::geometry
