#include "mapstation/geometry/rotation.hpp"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>

namespace mapstation::geometry {

Eigen::Matrix3d hat(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0.0, -v.z(), v.y(),
       v.z(), 0.0, -v.x(),
       -v.y(), v.x(), 0.0;
  return m;
}

Eigen::Vector3d vee(const Eigen::Matrix3d& m) {
  return 0.5 * Eigen::Vector3d(m(2, 1) - m(1, 2), m(0, 2) - m(2, 0), m(1, 0) - m(0, 1));
}

Eigen::Matrix3d rotationFromTaitBryan(const TaitBryan& a) {
  return (Eigen::AngleAxisd(a.om, Eigen::Vector3d::UnitX()) *
          Eigen::AngleAxisd(a.fi, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(a.ka, Eigen::Vector3d::UnitZ()))
      .toRotationMatrix();
}

TaitBryan taitBryanFromRotation(const Eigen::Matrix3d& R) {
  // Expanded: R(1,2) = -sin(om)cos(fi), R(2,2) = cos(om)cos(fi). Near gimbal lock these are tiny
  // and om is ill-conditioned, so fi and ka are then taken from Rx(om)^T R = Ry(fi) Rz(ka), whose
  // entries (0,2) = sin(fi), (2,2) = cos(fi), (1,0) = sin(ka), (1,1) = cos(ka) stay well
  // conditioned: whatever om is chosen, fi and ka compensate exactly.
  TaitBryan a;
  const double cos_fi = std::hypot(R(0, 0), R(0, 1));
  a.om = cos_fi > 1e-10 ? std::atan2(-R(1, 2), R(2, 2)) : 0.0;
  const Eigen::Matrix3d Q = Eigen::AngleAxisd(-a.om, Eigen::Vector3d::UnitX()).toRotationMatrix() * R;
  a.fi = std::atan2(Q(0, 2), Q(2, 2));
  a.ka = std::atan2(Q(1, 0), Q(1, 1));
  return a;
}

Eigen::Matrix3d rotationFromRodrigues(const Eigen::Vector3d& r) {
  const double theta2 = r.squaredNorm();
  const Eigen::Matrix3d K = hat(r);
  double a, b;  // R = I + a K + b K^2
  if (theta2 < 1e-12) {
    a = 1.0 - theta2 / 6.0;
    b = 0.5 - theta2 / 24.0;
  } else {
    const double theta = std::sqrt(theta2);
    a = std::sin(theta) / theta;
    b = (1.0 - std::cos(theta)) / theta2;
  }
  return Eigen::Matrix3d::Identity() + a * K + b * K * K;
}

Eigen::Vector3d rodriguesFromRotation(const Eigen::Matrix3d& R) {
  const double cos_theta = std::clamp(0.5 * (R.trace() - 1.0), -1.0, 1.0);
  const Eigen::Vector3d w = vee(R);  // = sin(theta) * axis
  const double sin_theta = w.norm();
  // atan2 keeps theta accurate near pi, where acos(cos_theta) loses digits.
  const double theta = std::atan2(sin_theta, cos_theta);
  if (theta < 1e-6) {
    return w * (1.0 + theta * theta / 6.0);  // first-order series of theta / sin(theta)
  }
  if (theta < M_PI - 1e-2) {
    return w * (theta / sin_theta);
  }
  // Near pi, sin(theta) -> 0: recover the axis from the symmetric part, R + R^T = 2 cos I + 2(1-cos) a a^T.
  const Eigen::Matrix3d S = 0.5 * (R + R.transpose()) - cos_theta * Eigen::Matrix3d::Identity();
  int k = 0;
  S.diagonal().maxCoeff(&k);
  Eigen::Vector3d axis = S.col(k) / std::sqrt(std::max(S(k, k), 1e-300));
  axis.normalize();
  if (axis.dot(w) < 0) axis = -axis;  // sign from the (small) antisymmetric part
  return axis * theta;
}

Eigen::Matrix3d rotationFromQuaternion(const Eigen::Quaterniond& q) {
  return q.normalized().toRotationMatrix();
}

Eigen::Quaterniond quaternionFromRotation(const Eigen::Matrix3d& R) {
  Eigen::Quaterniond q(R);
  q.normalize();
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  return q;
}

Eigen::Matrix3d nearestRotation(const Eigen::Matrix3d& M) {
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  D(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1.0 : 1.0;
  return svd.matrixU() * D * svd.matrixV().transpose();
}

bool isRotation(const Eigen::Matrix3d& R, double tol) {
  if (!R.allFinite()) return false;
  return (R * R.transpose() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() <= tol &&
         std::abs(R.determinant() - 1.0) <= tol;
}

double rotationAngle(const Eigen::Matrix3d& R) { return rodriguesFromRotation(R).norm(); }

}  // namespace mapstation::geometry
