#include "mapstation/geometry/se3.hpp"

#include <cmath>

namespace mapstation::geometry {
namespace {

// Left Jacobian of SO(3): V(phi) = I + (1-cos t)/t^2 K + (t - sin t)/t^3 K^2, with K = phi^.
Eigen::Matrix3d leftJacobianSO3(const Eigen::Vector3d& phi) {
  const double t2 = phi.squaredNorm();
  const Eigen::Matrix3d K = hat(phi);
  double a, b;
  if (t2 < 1e-10) {
    a = 0.5 - t2 / 24.0;
    b = 1.0 / 6.0 - t2 / 120.0;
  } else {
    const double t = std::sqrt(t2);
    a = (1.0 - std::cos(t)) / t2;
    b = (t - std::sin(t)) / (t2 * t);
  }
  return Eigen::Matrix3d::Identity() + a * K + b * K * K;
}

}  // namespace

Pose3 makePose(const Eigen::Matrix3d& R, const Eigen::Vector3d& t) {
  Pose3 T = Pose3::Identity();
  T.linear() = R;
  T.translation() = t;
  return T;
}

Pose3 poseFromTaitBryan(const Eigen::Vector3d& t, const TaitBryan& angles) {
  return makePose(rotationFromTaitBryan(angles), t);
}

Pose3 poseFromQuaternion(const Eigen::Vector3d& t, const Eigen::Quaterniond& q) {
  return makePose(rotationFromQuaternion(q), t);
}

Pose3 poseFromRodrigues(const Eigen::Vector3d& t, const Eigen::Vector3d& r) {
  return makePose(rotationFromRodrigues(r), t);
}

Pose3 se3Exp(const Vector6d& xi) {
  const Eigen::Vector3d rho = xi.head<3>();
  const Eigen::Vector3d phi = xi.tail<3>();
  return makePose(rotationFromRodrigues(phi), leftJacobianSO3(phi) * rho);
}

Vector6d se3Log(const Pose3& T) {
  const Eigen::Vector3d phi = rodriguesFromRotation(T.linear());
  Vector6d xi;
  // V is invertible for |phi| < 2 pi, which always holds since |phi| <= pi.
  xi.head<3>() = leftJacobianSO3(phi).inverse() * T.translation();
  xi.tail<3>() = phi;
  return xi;
}

Pose3 relativePose(const Pose3& T1, const Pose3& T2) { return T1.inverse(Eigen::Isometry) * T2; }

bool isValidPose(const Pose3& T, double tol) {
  return T.matrix().allFinite() && isRotation(T.linear(), tol);
}

Pose3 orthonormalized(const Pose3& T) { return makePose(nearestRotation(T.linear()), T.translation()); }

}  // namespace mapstation::geometry
