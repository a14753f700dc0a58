#pragma once
// Clouds for the loop proposal: each scan read and preprocessed once, and the local submap of a
// target scan (the scan and its neighbours along the trajectory, moved into its frame by the
// current poses, merged and voxel-downsampled), so a revisit from another direction or with
// another field of view still finds the structure the single scan did not see.
#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <vector>

#include "mapstation/geometry/se3.hpp"
#include "mapstation/registration/kdtree.hpp"
#include "mapstation/registration/loop_ranking.hpp"
#include "mapstation/registration/register_clouds.hpp"

namespace mapstation::registration::detail {

struct SubmapOptions {
  double path_metres = 3.0;   // neighbours within this much driven path of the target scan
  double seconds = 5.0;       // ... and (times known) within this many seconds
  std::size_t max_scans = 7;  // at most this many scans, the target included, spread evenly
};

// The target's neighbours: indices i with |s_i - s_target| <= path_metres (and |t_i - t_target|
// <= seconds when both times are known), thinned evenly to max_scans, the target always kept.
std::vector<std::size_t> submapMembers(std::size_t target, const std::vector<TrackPosition>& track,
                                       const SubmapOptions& options);

class LoopClouds {
 public:
  using Loader = std::function<std::vector<Eigen::Vector3d>(std::size_t)>;
  LoopClouds(Loader load, const RegistrationOptions& registration, SubmapOptions submap,
             const std::vector<geometry::Pose3>& poses, const std::vector<TrackPosition>& track);

  // A scan as a registration source (preprocessed, its own frame).
  const std::vector<Eigen::Vector3d>& source(std::size_t i);
  // The submap of scan i in its frame: as a registration target, and for the overlap check.
  const std::vector<Eigen::Vector3d>& target(std::size_t i) { return submap(i).target; }
  const KdTree& tree(std::size_t i) { return *submap(i).tree; }
  // The submap as a source (downsampled at voxel_size, whatever the method).
  const std::vector<Eigen::Vector3d>& submapPoints(std::size_t i) { return submap(i).points; }
  std::size_t members(std::size_t i) { return submap(i).members; }

  // Drops the least recently used clouds beyond the limits (scans, submaps). Call it only between
  // uses: references returned earlier are invalidated. A long session touches every scan; without
  // this the cache would hold all of them with their submaps and trees.
  void trim(std::size_t max_scans = 1500, std::size_t max_submaps = 300);

  double loading_seconds = 0.0, submap_seconds = 0.0;
  std::size_t scans_read = 0;

 private:
  struct Scan {
    std::vector<Eigen::Vector3d> source, target;
  };
  struct Submap {
    std::vector<Eigen::Vector3d> points, target;
    std::unique_ptr<KdTree> tree;
    std::size_t members = 0;
  };
  const Scan& scan(std::size_t i);
  const Submap& submap(std::size_t i);

  Loader load_;
  RegistrationOptions registration_;
  SubmapOptions submap_options_;
  const std::vector<geometry::Pose3>& poses_;
  const std::vector<TrackPosition>& track_;
  std::map<std::size_t, Scan> scans_;
  std::map<std::size_t, Submap> submaps_;
  std::map<std::size_t, std::uint64_t> scan_use_, submap_use_;  // last use, by index
  std::uint64_t clock_ = 0;
};

}  // namespace mapstation::registration::detail
