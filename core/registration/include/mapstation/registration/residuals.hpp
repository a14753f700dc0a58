#pragma once
// The residual models of the three methods and their Jacobians, exposed so tests check them
// against numeric differences. The pose T = T_target_source is perturbed on the right,
// T * exp(delta) with delta = (rho, phi) in the source frame (geometry::se3Exp order): the frame in
// which a pose-graph edge T_from_to is perturbed, so J^T W J is directly the edge's information.
// With q = T exp(delta) p ~ R (p + rho + phi x p) + t, dq/d delta = [R, -R [p]x].
#include <Eigen/Core>

#include "mapstation/geometry/se3.hpp"

namespace mapstation::registration {

using Matrix36d = Eigen::Matrix<double, 3, 6>;
using Matrix16d = Eigen::Matrix<double, 1, 6>;

// d(T exp(delta) p)/d delta at delta = 0.
Matrix36d transformedPointJacobian(const geometry::Pose3& T, const Eigen::Vector3d& p);

// Point-to-point (eq. 7 of the seed): r = T p - q.
Eigen::Vector3d pointToPointResidual(const geometry::Pose3& T, const Eigen::Vector3d& p, const Eigen::Vector3d& q,
                                     Matrix36d* jacobian = nullptr);

// Point-to-plane: r = n^T (T p - q), n the unit normal of the target surface at q.
double pointToPlaneResidual(const geometry::Pose3& T, const Eigen::Vector3d& p, const Eigen::Vector3d& q,
                            const Eigen::Vector3d& n, Matrix16d* jacobian = nullptr);

// NDT (eq. 10): r = L^T (T p - mu) with L L^T = Sigma^-1 of the cell, so |r|^2 is the Mahalanobis
// distance (T p - mu)^T Sigma^-1 (T p - mu). `sqrt_information` is L^T.
Eigen::Vector3d ndtResidual(const geometry::Pose3& T, const Eigen::Vector3d& p, const Eigen::Vector3d& mu,
                            const Eigen::Matrix3d& sqrt_information, Matrix36d* jacobian = nullptr);

}  // namespace mapstation::registration
