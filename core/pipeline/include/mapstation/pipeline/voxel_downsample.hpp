#pragma once
// Voxel-grid downsampling by hashing: space is cut into cubes of edge `voxel_size` and every
// occupied cube yields one point, the centroid of the points in it (intensity, time and colour
// averaged the same way). Clouds can be added one after another, so a merged map of many scans
// is downsampled without ever holding all of their points.
#include <cstddef>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "mapstation/geometry/point_cloud.hpp"

namespace mapstation::pipeline {

class VoxelAccumulator {
 public:
  // Throws std::invalid_argument unless voxel_size is finite and > 0.
  explicit VoxelAccumulator(double voxel_size);

  // Points with a NaN/Inf coordinate are skipped (counted). A field (intensity, time, colour)
  // survives only if every added cloud has it, as with PointCloud::append. Throws
  // std::invalid_argument for a point so far out that its voxel index overflows.
  void add(const geometry::PointCloud& cloud);

  std::size_t voxelCount() const { return voxels_.size(); }
  std::size_t pointsAdded() const { return points_added_; }
  std::size_t skippedNonFinite() const { return skipped_non_finite_; }

  // One point per voxel, in the order the voxels were first reached (deterministic).
  geometry::PointCloud centroids() const;

 private:
  struct Key {
    std::int64_t x, y, z;
    bool operator==(const Key& o) const { return x == o.x && y == o.y && z == o.z; }
  };
  struct KeyHash {
    std::size_t operator()(const Key& k) const;
  };
  struct Sums {
    double x = 0, y = 0, z = 0, intensity = 0, time = 0, r = 0, g = 0, b = 0;
    std::size_t count = 0;
  };

  double voxel_size_;
  std::unordered_map<Key, std::size_t, KeyHash> index_;  // voxel -> position in voxels_
  std::vector<Sums> voxels_;
  bool any_cloud_ = false;
  bool has_intensity_ = true, has_time_ = true, has_rgb_ = true;
  std::size_t points_added_ = 0, skipped_non_finite_ = 0;
};

// One-shot form of VoxelAccumulator.
geometry::PointCloud voxelDownsample(const geometry::PointCloud& cloud, double voxel_size);

}  // namespace mapstation::pipeline
