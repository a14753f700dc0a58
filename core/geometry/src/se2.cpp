#include "mapstation/geometry/se2.hpp"

#include <cmath>

namespace mapstation::geometry {

double normalizeAngle(double a) {
  a = std::remainder(a, 2.0 * M_PI);  // [-pi, pi]
  return a <= -M_PI ? a + 2.0 * M_PI : a;
}

Pose2 Pose2::operator*(const Pose2& o) const {
  const double c = std::cos(theta), s = std::sin(theta);
  return {x + c * o.x - s * o.y, y + s * o.x + c * o.y, normalizeAngle(theta + o.theta)};
}

Eigen::Vector2d Pose2::operator*(const Eigen::Vector2d& p) const {
  const double c = std::cos(theta), s = std::sin(theta);
  return {x + c * p.x() - s * p.y(), y + s * p.x() + c * p.y()};
}

Pose2 Pose2::inverse() const {
  const double c = std::cos(theta), s = std::sin(theta);
  return {-c * x - s * y, s * x - c * y, normalizeAngle(-theta)};
}

Eigen::Matrix3d Pose2::matrix() const {
  const double c = std::cos(theta), s = std::sin(theta);
  Eigen::Matrix3d m;
  m << c, -s, x, s, c, y, 0, 0, 1;
  return m;
}

Pose2 Pose2::fromMatrix(const Eigen::Matrix3d& m) {
  return {m(0, 2), m(1, 2), std::atan2(m(1, 0), m(0, 0))};
}

Pose3 Pose2::toPose3() const {
  return makePose(Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitZ()).toRotationMatrix(),
                  Eigen::Vector3d(x, y, 0.0));
}

Pose2 Pose2::fromPose3(const Pose3& T) {
  const Eigen::Matrix3d& R = T.linear();
  return {T.translation().x(), T.translation().y(), std::atan2(R(1, 0), R(0, 0))};
}

bool Pose2::isFinite() const { return std::isfinite(x) && std::isfinite(y) && std::isfinite(theta); }

Pose2 relativePose(const Pose2& a, const Pose2& b) { return a.inverse() * b; }

Pose2 se2Exp(const Eigen::Vector3d& xi) {
  const double w = xi.z();
  double a, b;  // V = [a -b; b a]
  if (std::abs(w) < 1e-9) {
    a = 1.0 - w * w / 6.0;
    b = 0.5 * w;
  } else {
    a = std::sin(w) / w;
    b = (1.0 - std::cos(w)) / w;
  }
  return {a * xi.x() - b * xi.y(), b * xi.x() + a * xi.y(), normalizeAngle(w)};
}

Eigen::Vector3d se2Log(const Pose2& p) {
  const double w = p.theta;
  double a, b;
  if (std::abs(w) < 1e-9) {
    a = 1.0 - w * w / 6.0;
    b = 0.5 * w;
  } else {
    a = std::sin(w) / w;
    b = (1.0 - std::cos(w)) / w;
  }
  const double det = a * a + b * b;  // V^-1 = [a b; -b a] / det
  return {(a * p.x + b * p.y) / det, (-b * p.x + a * p.y) / det, w};
}

}  // namespace mapstation::geometry
