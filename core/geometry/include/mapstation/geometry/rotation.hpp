#pragma once
// Rotation parameterizations used across MapStation: Tait-Bryan angles (HDMapping's convention),
// unit quaternions and Rodrigues (axis-angle) vectors, with conversions both ways.
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace mapstation::geometry {

// Tait-Bryan angles in HDMapping's convention: R = Rx(om) * Ry(fi) * Rz(ka), radians.
struct TaitBryan {
  double om = 0.0;  // about x, applied last (outermost)
  double fi = 0.0;  // about y, in [-pi/2, pi/2] when produced by taitBryanFromRotation
  double ka = 0.0;  // about z, applied first (innermost)
};

// Skew-symmetric matrix of v, so that hat(v) * w == v.cross(w).
Eigen::Matrix3d hat(const Eigen::Vector3d& v);
// Inverse of hat() for a skew-symmetric matrix (uses the antisymmetric part).
Eigen::Vector3d vee(const Eigen::Matrix3d& m);

Eigen::Matrix3d rotationFromTaitBryan(const TaitBryan& angles);
// At gimbal lock (fi = +-pi/2) only om +- ka is observable; om is then set to 0.
TaitBryan taitBryanFromRotation(const Eigen::Matrix3d& R);

// Rodrigues vector r = angle * axis; this is the SO(3) exponential map.
Eigen::Matrix3d rotationFromRodrigues(const Eigen::Vector3d& r);
// SO(3) logarithm; the angle |r| lies in [0, pi]. Stable near 0 and near pi.
Eigen::Vector3d rodriguesFromRotation(const Eigen::Matrix3d& R);

// The quaternion is normalized first; a zero or non-finite quaternion yields NaNs (callers validate).
Eigen::Matrix3d rotationFromQuaternion(const Eigen::Quaterniond& q);
// Returns the unit quaternion with w >= 0 (one of the two that represent R).
Eigen::Quaterniond quaternionFromRotation(const Eigen::Matrix3d& R);

// Nearest rotation matrix (Frobenius norm) to M, e.g. for matrices printed with 6 significant digits.
Eigen::Matrix3d nearestRotation(const Eigen::Matrix3d& M);
// True when R is orthonormal with det +1 within tol.
bool isRotation(const Eigen::Matrix3d& R, double tol = 1e-6);
// Angle of the rotation R in [0, pi].
double rotationAngle(const Eigen::Matrix3d& R);

}  // namespace mapstation::geometry
