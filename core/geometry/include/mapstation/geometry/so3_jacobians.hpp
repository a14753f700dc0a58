#pragma once
// Jacobians of the SO(3) exponential map, shared by the inertial propagation (core/odometry) and
// the Rodrigues parameterization of the pose graph (core/posegraph).
#include <Eigen/Core>

namespace mapstation::geometry {

// The right Jacobian Jr(phi): Exp(phi + d) ~ Exp(phi) Exp(Jr(phi) d) for a small d, that is
//   Jr(phi) = I - (1 - cos t) / t^2 [phi]x + (t - sin t) / t^3 [phi]x^2,  t = |phi|
// (Sola, Deray & Atchuthan, "A micro Lie theory", 2018, eq. 143), with its Taylor series
// I - [phi]x / 2 + [phi]x^2 / 6 below t = 1e-5, where the closed form loses digits.
Eigen::Matrix3d so3RightJacobian(const Eigen::Vector3d& phi);

}  // namespace mapstation::geometry
