#pragma once
// SE(3) poses on Eigen: construction from the rotation parameterizations, exp/log maps, relative poses.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "mapstation/geometry/rotation.hpp"

namespace mapstation::geometry {

using Pose3 = Eigen::Isometry3d;
using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

Pose3 makePose(const Eigen::Matrix3d& R, const Eigen::Vector3d& t);
Pose3 poseFromTaitBryan(const Eigen::Vector3d& t, const TaitBryan& angles);
Pose3 poseFromQuaternion(const Eigen::Vector3d& t, const Eigen::Quaterniond& q);
Pose3 poseFromRodrigues(const Eigen::Vector3d& t, const Eigen::Vector3d& r);

// Tangent vector xi = (rho, phi): translation part first, then the rotation (Rodrigues) part.
// exp(xi) = [exp(phi^), V(phi) rho; 0 1], the group exponential (not a split "t and R" map).
Pose3 se3Exp(const Vector6d& xi);
Vector6d se3Log(const Pose3& T);

// T12 = T1^-1 * T2: the pose of frame 2 seen from frame 1.
Pose3 relativePose(const Pose3& T1, const Pose3& T2);

// Every entry finite and the rotation block orthonormal within tol.
bool isValidPose(const Pose3& T, double tol = 1e-6);

// Projects the rotation block onto SO(3) (for matrices read with few significant digits).
Pose3 orthonormalized(const Pose3& T);

}  // namespace mapstation::geometry
