#pragma once
// Coverage time of a path under the rest-to-rest kinematic model of the seed and of Bähnemann et
// al. (2021): the robot drives each straight run with a trapezoidal velocity profile (accelerate
// at a_max, cruise at v_max, brake at a_max) and comes to a full stop at every sharp turn. Gentle
// bends (turn below sharp_turn_deg) are driven through at no more than sqrt(a_max / curvature),
// the curvature taken as the turn angle over the mean of the neighbouring segments. These are the
// conventions of the independent checker (../shared/tools/coverage/check_plan.py).
#include <Eigen/Core>
#include <string>
#include <vector>

namespace mapstation::planning {

struct KinematicLimits {
  double v_max = 1.0;           // m/s, the seed's robot
  double a_max = 0.3;           // m/s², used for both acceleration and braking
  double sharp_turn_deg = 5.0;  // turns above this are full stops (rest-to-rest), the checker's 5°
  std::string validate() const;  // empty when valid
};

// Time to drive `length` metres from rest to rest: 2·sqrt(L/a) when v_max is never reached,
// else L/v + v/a.
double restToRestTime(double length, const KinematicLimits& limits);

// Time of a segment of `length` entered at v0 and left at v1 (both reachable under a_max), with
// the fastest profile under v_max.
double segmentTime(double length, double v0, double v1, const KinematicLimits& limits);

struct PathTiming {
  std::vector<double> t;      // time at each vertex, t[0] = 0
  std::vector<double> v;      // speed at each vertex (m/s): 0 at the ends and at full stops
  double total_time = 0.0;    // s
  double length = 0.0;        // m
  int sharp_turns = 0;        // vertices where the robot stops (excluding the ends)
};

// Times along a polyline (metres). Repeated vertices are allowed (zero-length segments take no time).
PathTiming timePath(const std::vector<Eigen::Vector2d>& path, const KinematicLimits& limits);
// timePath(path, limits).total_time, the same number, without allocating per call (the planner
// times many small windows and candidate paths).
double pathTime(const std::vector<Eigen::Vector2d>& path, const KinematicLimits& limits);

}  // namespace mapstation::planning
