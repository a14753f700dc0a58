#include "mapstation/refine/relative_pose_residual.hpp"

#include "mapstation/geometry/rotation.hpp"

namespace mapstation::refine {
namespace {

// ad(xi) for xi = (rho, phi): [[phi^, rho^], [0, phi^]], the derivative of the adjoint.
Matrix6d smallAdjoint(const Vector6d& xi) {
  Matrix6d ad = Matrix6d::Zero();
  const Eigen::Matrix3d phi_hat = geometry::hat(xi.tail<3>());
  ad.topLeftCorner<3, 3>() = phi_hat;
  ad.topRightCorner<3, 3>() = geometry::hat(xi.head<3>());
  ad.bottomRightCorner<3, 3>() = phi_hat;
  return ad;
}

}  // namespace

Matrix6d adjoint(const Pose3& T) {
  Matrix6d ad = Matrix6d::Zero();
  const Eigen::Matrix3d R = T.linear();
  ad.topLeftCorner<3, 3>() = R;
  ad.topRightCorner<3, 3>() = geometry::hat(T.translation()) * R;
  ad.bottomRightCorner<3, 3>() = R;
  return ad;
}

Vector6d relativePoseResidual(const Pose3& T_from, const Pose3& T_to, const Pose3& measurement) {
  return geometry::se3Log(measurement.inverse() * T_from.inverse() * T_to);
}

RelativePoseLinearization linearizeRelativePose(const Pose3& T_from, const Pose3& T_to, const Pose3& measurement) {
  // With T_from <- exp(a) T_from and T_to <- exp(b) T_to:
  //   Z^-1 T_from^-1 exp(-a) exp(b) T_to ~= E exp(Ad(T_to^-1) (b - a)),   E = Z^-1 T_from^-1 T_to,
  // and log(E exp(eta)) ~= r + Jr^-1(r) eta with Jr^-1(r) ~= I + ad(r) / 2.
  RelativePoseLinearization lin;
  lin.residual = relativePoseResidual(T_from, T_to, measurement);
  const Matrix6d jr_inv = Matrix6d::Identity() + 0.5 * smallAdjoint(lin.residual);
  lin.jacobian_to = jr_inv * adjoint(T_to.inverse());
  lin.jacobian_from = -lin.jacobian_to;
  return lin;
}

}  // namespace mapstation::refine
