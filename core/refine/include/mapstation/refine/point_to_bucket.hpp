#pragma once
// The point term of multiview NDT (eq. 10 with W = Sigma^-1): a scan point p, moved into the
// world by its scan's pose T, against the mean mu of the bucket it falls in,
//   e = T p - mu,   cost e^T W e.
// Poses are perturbed on the left, T <- exp(delta) T with delta = (rho, phi), so the world point
// moves by rho + phi x (T p) and de/d(delta) = [I, -(T p)^]. The bucket's mean and W are held
// fixed within an iteration (rebuilt from the moved points at the next one).
#include <Eigen/Core>

#include "mapstation/geometry/rotation.hpp"

namespace mapstation::refine {

using Matrix36d = Eigen::Matrix<double, 3, 6>;

inline Matrix36d pointToBucketJacobian(const Eigen::Vector3d& world_point) {
  Matrix36d J;
  J.leftCols<3>().setIdentity();
  J.rightCols<3>() = -geometry::hat(world_point);
  return J;
}

}  // namespace mapstation::refine
