#include "mapstation/registration/residuals.hpp"

namespace mapstation::registration {
namespace {

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

}  // namespace

Matrix36d transformedPointJacobian(const geometry::Pose3& T, const Eigen::Vector3d& p) {
  Matrix36d J;
  const Eigen::Matrix3d R = T.linear();
  J.leftCols<3>() = R;
  J.rightCols<3>() = -R * skew(p);
  return J;
}

Eigen::Vector3d pointToPointResidual(const geometry::Pose3& T, const Eigen::Vector3d& p, const Eigen::Vector3d& q,
                                     Matrix36d* jacobian) {
  if (jacobian) *jacobian = transformedPointJacobian(T, p);
  return T * p - q;
}

double pointToPlaneResidual(const geometry::Pose3& T, const Eigen::Vector3d& p, const Eigen::Vector3d& q,
                            const Eigen::Vector3d& n, Matrix16d* jacobian) {
  if (jacobian) *jacobian = n.transpose() * transformedPointJacobian(T, p);
  return n.dot(T * p - q);
}

Eigen::Vector3d ndtResidual(const geometry::Pose3& T, const Eigen::Vector3d& p, const Eigen::Vector3d& mu,
                            const Eigen::Matrix3d& sqrt_information, Matrix36d* jacobian) {
  if (jacobian) *jacobian = sqrt_information * transformedPointJacobian(T, p);
  return sqrt_information * (T * p - mu);
}

}  // namespace mapstation::registration
