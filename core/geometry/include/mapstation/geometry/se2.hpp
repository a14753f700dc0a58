#pragma once
// SE(2) poses (x, y, theta) for 2D pose graphs and grid maps.
#include <Eigen/Core>

#include "mapstation/geometry/se3.hpp"

namespace mapstation::geometry {

// Wraps an angle into (-pi, pi].
double normalizeAngle(double a);

struct Pose2 {
  double x = 0.0;
  double y = 0.0;
  double theta = 0.0;  // radians, kept in (-pi, pi] by the operations below

  Pose2() = default;
  Pose2(double x_, double y_, double theta_) : x(x_), y(y_), theta(theta_) {}

  Pose2 operator*(const Pose2& other) const;
  Eigen::Vector2d operator*(const Eigen::Vector2d& p) const;
  Pose2 inverse() const;
  Eigen::Matrix3d matrix() const;  // homogeneous 3x3
  static Pose2 fromMatrix(const Eigen::Matrix3d& m);
  // Embeds in SE(3) as a rotation about z; fromPose3 drops z, roll and pitch.
  Pose3 toPose3() const;
  static Pose2 fromPose3(const Pose3& T);
  bool isFinite() const;
};

// a^-1 * b
Pose2 relativePose(const Pose2& a, const Pose2& b);

// Group exponential/logarithm with tangent (vx, vy, omega).
Pose2 se2Exp(const Eigen::Vector3d& xi);
Eigen::Vector3d se2Log(const Pose2& p);

}  // namespace mapstation::geometry
