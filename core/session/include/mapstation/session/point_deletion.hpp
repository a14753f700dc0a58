#pragma once
// One crop edit of one scan: a removal volume in the scan's own frame, so the deletion follows
// the scan through every later pose change (odometry, pose graph, refine) and names the same
// points whatever pose set places the scan. Kept in Session::point_deletions (session.json's
// optional "point_deletions"); the functions and the Command are in point_deletions.hpp.
#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <vector>

namespace mapstation::session {

// The volume is the prism the operator drew on the screen: q = projection * (x, y, z, 1) of a
// point of the scan's cloud (its own frame) gives the screen position (q.x / q.w, q.y / q.w) and
// the depth along the view q.z (metres, not divided). A point is deleted when q.w > 0, the screen
// position lies inside `outline` (a simple polygon: a box has 4 corners) and depth_min <= q.z <=
// depth_max (the depth span of the points the operator selected, so nothing far behind or in
// front of them goes too) and, when the view cut its ceiling, the point lies at or below that cut.
struct PointDeletion {
  std::int64_t scan = 0;  // ScanId
  Eigen::Matrix4d projection = Eigen::Matrix4d::Identity();
  std::vector<Eigen::Vector2d> outline;
  double depth_min = 0.0, depth_max = 0.0;
  // The view's ceiling cut when the crop was made, as a plane in the scan's frame: only points with
  // ceiling.dot((x, y, z, 1)) <= 0 (world height at or below the cut, under the pose the scan had
  // then) are deleted. The view drew none above it, so the operator selected none of them. Absent:
  // the view had no cut (and older files).
  std::optional<Eigen::Vector4d> ceiling;

  bool contains(const Eigen::Vector3d& point_in_scan) const;
  bool operator==(const PointDeletion& other) const;
};

}  // namespace mapstation::session
