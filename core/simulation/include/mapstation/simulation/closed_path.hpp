#pragma once
// A smooth closed path on the floor, parameterised by arc length, with exact first and second
// derivatives so the trajectory built on it has exact velocity, acceleration and angular rate.
//
// Construction: the closed polygon of waypoints gets circular fillets of `corner_radius` at
// every corner; the rounded polygon is sampled every ~`control_spacing` metres and the samples
// become the control points of a periodic uniform cubic B-spline, which is C2 (continuous
// curvature, hence continuous acceleration: no IMU spikes at the line-arc joints). Arc length
// along the spline is integrated by Gauss-Legendre quadrature and inverted by Newton steps.
// The path starts (s = 0) at the midpoint of the segment waypoint[0] -> waypoint[1].
#include <Eigen/Core>
#include <string>
#include <vector>

namespace mapstation::simulation {

struct PathOptions {
  std::vector<Eigen::Vector2d> waypoints;  // corners of the closed polygon, metres, >= 3
  // Fillet radius: at walking speed v the yaw rate is about v / r and the lateral acceleration
  // v^2 / r, so 2.5 m keeps 1 m/s within 0.4 rad/s and 0.4 m/s^2.
  double corner_radius = 2.5;
  // Spacing of the B-spline control points; smaller follows the fillets more closely, but the
  // curvature then changes faster at the line-arc joints.
  double control_spacing = 1.0;

  // Empty when valid, else what is wrong (fillets that do not fit their segments included).
  std::string validate() const;
};

// The path at one arc length.
struct PathPoint {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  Eigen::Vector2d tangent = Eigen::Vector2d::UnitX();         // dp/ds, unit
  Eigen::Vector2d curvature_vector = Eigen::Vector2d::Zero();  // d2p/ds2
  double curvature = 0.0;  // signed, positive turning left (counter-clockwise)
  double heading = 0.0;    // atan2 of the tangent, radians
};

class ClosedPath {
 public:
  // Throws std::invalid_argument with validate()'s message when the options are not valid.
  explicit ClosedPath(const PathOptions& options);

  double length() const { return length_; }
  // `s` is taken modulo length(), so the path can be driven round any number of times.
  PathPoint at(double s) const;
  const std::vector<Eigen::Vector2d>& controlPoints() const { return control_; }

 private:
  struct SplineDerivatives {
    Eigen::Vector2d p, dp, ddp;  // w.r.t. the spline parameter u
  };
  SplineDerivatives evaluate(double u) const;
  double speedIntegral(double u0, double u1) const;  // integral of |dp/du| from u0 to u1
  double parameterAt(double s) const;                 // u with arc length s, s in [0, length)

  std::vector<Eigen::Vector2d> control_;
  std::vector<double> cumulative_;  // arc length at u = k / kSubdivisions
  double length_ = 0.0;
};

}  // namespace mapstation::simulation
