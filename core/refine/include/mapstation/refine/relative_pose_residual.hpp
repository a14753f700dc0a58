#pragma once
// The relative-pose prior between two scan poses (an odometry or loop-closure measurement):
//   r = log(Z^-1 * T_from^-1 * T_to)        (6-vector, translation part first, se3Log)
// with cost r^T * Information * r. Poses are perturbed on the left, T <- exp(delta) * T, as in
// the point terms of multiview_ndt.cpp. Self-contained, so it is checked numerically on its own.
#include "mapstation/geometry/se3.hpp"

namespace mapstation::refine {

using geometry::Matrix6d;
using geometry::Pose3;
using geometry::Vector6d;

struct RelativePoseLinearization {
  Vector6d residual = Vector6d::Zero();
  Matrix6d jacobian_from = Matrix6d::Zero();  // d r / d delta_from
  Matrix6d jacobian_to = Matrix6d::Zero();    // d r / d delta_to
};

// Adjoint of T for tangent vectors (rho, phi): exp(Ad_T xi) = T exp(xi) T^-1.
Matrix6d adjoint(const Pose3& T);

Vector6d relativePoseResidual(const Pose3& T_from, const Pose3& T_to, const Pose3& measurement);

// Residual and Jacobians. The inverse right Jacobian of SE(3) is taken to first order,
// I + ad(r)/2, exact enough for the small residuals of a prior near its optimum.
RelativePoseLinearization linearizeRelativePose(const Pose3& T_from, const Pose3& T_to, const Pose3& measurement);

}  // namespace mapstation::refine
