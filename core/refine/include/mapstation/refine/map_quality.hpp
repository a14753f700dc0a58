#pragma once
// How sharp a map is, to judge a refinement without ground truth:
//  - mean map entropy (MME): for sampled map points, h = 1/2 ln det(2 pi e Sigma) of the points
//    within `entropy_radius`; lower is crisper (Razlaw et al., "Evaluation of registration
//    methods for sparse 3D laser scans", ECMR 2015);
//  - mean plane thickness: the smallest covariance eigenvalue of planar buckets (a cube grid of
//    `bucket_size`), in m^2 as the issue defines it, and its square root (a length) for people.
// Both use the same fixed rules before and after, so they compare.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "mapstation/geometry/se3.hpp"

namespace mapstation::refine {

struct MapQualityOptions {
  double entropy_radius = 0.3;     // metres
  int min_entropy_neighbours = 10;  // fewer: the point is left out
  // About this many query points, spread evenly over the map (every k-th point); 0 = all.
  std::size_t max_entropy_queries = 50000;
  double bucket_size = 0.3;
  int min_points_per_plane = 10;
  // Planar: smallest eigenvalue <= ratio * middle one. 0.1 keeps out corners and edges (two
  // surfaces in one bucket, whose "thickness" is not a plane's) while a wall doubled by a
  // misalignment of up to about 5 cm still counts, so a blurred map is not flattered much.
  double planarity_ratio = 0.1;
  int threads = 0;  // 0 = all cores

  std::string validate() const;
};

struct MapQuality {
  double mean_map_entropy = 0.0;
  std::size_t entropy_points = 0;  // query points with enough neighbours
  double mean_plane_thickness = 0.0;  // mean smallest eigenvalue, m^2
  double mean_plane_sigma = 0.0;      // mean sqrt(smallest eigenvalue), metres
  std::size_t planar_buckets = 0;
  std::size_t buckets = 0;            // with >= min_points_per_plane points
  std::size_t points = 0;
  double seconds = 0.0;

  std::string summary() const;
};

// Throws std::invalid_argument for invalid options or scans/poses of different counts.
MapQuality measureMapQuality(const std::vector<std::vector<Eigen::Vector3d>>& scans,
                             const std::vector<geometry::Pose3>& poses, const MapQualityOptions& options = {});

// Per-scan pose change between two pose lists of the same length.
struct PoseChange {
  double mean_translation = 0.0, max_translation = 0.0;  // metres
  double mean_rotation = 0.0, max_rotation = 0.0;        // radians
  std::size_t max_translation_scan = 0;
};
PoseChange poseChange(const std::vector<geometry::Pose3>& before, const std::vector<geometry::Pose3>& after);

}  // namespace mapstation::refine
