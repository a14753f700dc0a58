#include "mapstation/geometry/so3_jacobians.hpp"

#include <cmath>

#include "mapstation/geometry/rotation.hpp"

namespace mapstation::geometry {

Eigen::Matrix3d so3RightJacobian(const Eigen::Vector3d& phi) {
  const double theta2 = phi.squaredNorm();
  const Eigen::Matrix3d K = hat(phi);
  if (theta2 < 1e-10) return Eigen::Matrix3d::Identity() - 0.5 * K + (1.0 / 6.0) * K * K;
  const double theta = std::sqrt(theta2);
  return Eigen::Matrix3d::Identity() - (1.0 - std::cos(theta)) / theta2 * K +
         (theta - std::sin(theta)) / (theta2 * theta) * K * K;
}

}  // namespace mapstation::geometry
