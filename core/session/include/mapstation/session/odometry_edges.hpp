#pragma once
// Odometry edges of the pose graph, weighted by a drift model instead of a registration's JᵀJ.
//
// A scan-to-map registration's JᵀJ says how well one scan sits in the local map (0.5 mm and
// 0.002 deg for thousands of points), not how far the odometry drifts: the error of a LiDAR
// odometry is a slow, correlated drift of up to about 1 % of the distance travelled. Edges that
// claim sub-millimetres cannot be bent by accepted loop closures, so the chain keeps its drift. The model below gives
// each edge the uncertainty of the drift it accumulates over its own motion, so loops can
// distribute the end-point error along the chain. Used by `mapstation new --odometry` (imported
// trajectories) and by the pipeline's odometry step alike.
#include <string>
#include <vector>

#include "mapstation/session/session.hpp"

namespace mapstation::session {

// Standard deviations of the odometry error accumulated over one edge, each growing with the
// motion of the edge; the terms add in quadrature (independent sources). Where the defaults come
// from is in odometry_edges.cpp (measured: our odometry step against the simulator's truth,
// FAST-LIO2 on hku_mb against its loop-closed poses).
struct OdometryDriftModel {
  // Metres of translation error per metre travelled (0.01 = 1 % of the distance): the order of
  // LiDAR odometry errors over short spans (ours: 0.65 % over 1 m on the simulated garage).
  double translation_per_metre = 0.01;
  // Radians of rotation error per metre travelled: heading drift while driving straight
  // (0.0002 rad/m = 0.011 deg/m; ours: 0.007 deg/m over 10 m, 0.035 deg over 1 m).
  double rotation_per_metre = 0.0002;
  // Radians of rotation error per radian turned: scale error of the turn (0.01 = 1 %), for
  // fast turns where scan-to-map registration is least constrained. A judgement, not measured.
  double rotation_per_radian = 0.01;
  // Floors (added in quadrature) so that a robot standing still is not infinitely certain: the
  // noise of registering one scan (ours: 3.8 mm and 0.020 deg per 0.1 m scan step; the rotation
  // floor leaves a margin of 3 for real sensors).
  double translation_floor = 0.005;  // metres
  double rotation_floor = 0.001;     // radians (0.057 deg)

  // "" when usable; otherwise which field is wrong (every field finite and >= 0, floors > 0 so
  // the information stays finite).
  std::string validate() const;
  // "1 %/m, 0.0115 deg/m, 1 %/rad, floors 5 mm, 0.0573 deg": for summaries.
  std::string summary() const;
};

// The 6x6 information over (x, y, z, rx, ry, rz) of the tangent of `relative` (T_from_to),
// PoseGraphEdge::information's convention: diagonal, 1/σt² on the translation block and 1/σr²
// on the rotation block, with
//   σt² = floor_t² + (translation_per_metre d)²
//   σr² = floor_r² + (rotation_per_metre d)² + (rotation_per_radian θ)²
// for the distance d = |t| and the turned angle θ = |log R| of the relative pose.
// Throws std::invalid_argument for a model that does not validate().
Matrix6d odometryInformation(const Pose3& relative, const OdometryDriftModel& model = {});

// One edge (kind "odometry") from each scan to the next scan in session order, between
// consecutive scans that both have a pose in `set`; measurement T_from_to, information from the
// model. A scan without a pose breaks the chain there (no edge jumps over it).
std::vector<PoseGraphEdge> odometryEdgeChain(const Session& session, PoseSet set,
                                             const OdometryDriftModel& model = {});

}  // namespace mapstation::session
