#pragma once
// Edge errors in g2o's convention and their analytic Jacobians.
//  SE(3): E = Z^-1 * Ti^-1 * Tj, e = (t_E, vec(q_E)) with q_E's w >= 0 (g2o's toVectorMQT);
//  SE(2): E = Z^-1 * Ti^-1 * Tj, e = (t_E, wrap(theta_E)).
// chi2 = e' Omega e (no 1/2). The SE(3) Jacobians are taken w.r.t. the body perturbation
// t' = t + R dt, R' = R Exp(dphi) of each end (parameterization.hpp chains them to the parameters);
// the SE(2) ones w.r.t. (x, y, theta) directly (all additive).
#include <Eigen/Core>

#include "mapstation/geometry/se2.hpp"
#include "mapstation/geometry/se3.hpp"

namespace mapstation::posegraph {

using Matrix6d = geometry::Matrix6d;
using Vector6d = geometry::Vector6d;

// The error of the relative pose A = Ti^-1 Tj against Z (Z_inv = Z^-1 is passed precomputed).
Vector6d errorSE3(const geometry::Pose3& Z_inv, const geometry::Pose3& Ti, const geometry::Pose3& Tj);
// Also fills Ji, Jj (d e / d body perturbation of Ti, Tj). For a prior, pass Ti = identity and
// ignore Ji.
Vector6d errorSE3(const geometry::Pose3& Z_inv, const geometry::Pose3& Ti, const geometry::Pose3& Tj,
                  Matrix6d* Ji, Matrix6d* Jj);

Eigen::Vector3d errorSE2(const geometry::Pose2& Z_inv, const geometry::Pose2& Ti, const geometry::Pose2& Tj,
                         Eigen::Matrix3d* Ji = nullptr, Eigen::Matrix3d* Jj = nullptr);

}  // namespace mapstation::posegraph
