#include "mapstation/posegraph/residuals.hpp"

#include <Eigen/Geometry>

namespace mapstation::posegraph {

Vector6d errorSE3(const geometry::Pose3& Z_inv, const geometry::Pose3& Ti, const geometry::Pose3& Tj) {
  return errorSE3(Z_inv, Ti, Tj, nullptr, nullptr);
}

Vector6d errorSE3(const geometry::Pose3& Z_inv, const geometry::Pose3& Ti, const geometry::Pose3& Tj,
                  Matrix6d* Ji, Matrix6d* Jj) {
  const Eigen::Matrix3d Ri_T = Ti.linear().transpose();
  const Eigen::Matrix3d R_A = Ri_T * Tj.linear();
  const Eigen::Vector3d t_A = Ri_T * (Tj.translation() - Ti.translation());
  const Eigen::Matrix3d& R_zi = Z_inv.linear();
  const Eigen::Matrix3d R_E = R_zi * R_A;
  Eigen::Quaterniond q(R_E);
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();  // g2o's toVectorMQT: the representative with w >= 0
  Vector6d e;
  e.head<3>() = R_zi * t_A + Z_inv.translation();
  e.tail<3>() = q.vec();
  if (Ji || Jj) {
    // d vec(q * (1, w/2)) / dw = (w_q I + [v]x) / 2 for a right perturbation w of R_E.
    const Eigen::Matrix3d G = 0.5 * (q.w() * Eigen::Matrix3d::Identity() + geometry::hat(q.vec()));
    if (Jj) {
      // Tj' = Tj Exp(d): t_A' = t_A + R_A dt, R_E' = R_E Exp(dphi).
      Jj->setZero();
      Jj->topLeftCorner<3, 3>() = R_E;
      Jj->bottomRightCorner<3, 3>() = G;
    }
    if (Ji) {
      // Ti' = Ti Exp(d): t_A' = t_A - dt + [t_A]x dphi, R_E' = R_E Exp(-R_A^T dphi).
      Ji->setZero();
      Ji->topLeftCorner<3, 3>() = -R_zi;
      Ji->topRightCorner<3, 3>() = R_zi * geometry::hat(t_A);
      Ji->bottomRightCorner<3, 3>() = -G * R_A.transpose();
    }
  }
  return e;
}

Eigen::Vector3d errorSE2(const geometry::Pose2& Z_inv, const geometry::Pose2& Ti, const geometry::Pose2& Tj,
                         Eigen::Matrix3d* Ji, Eigen::Matrix3d* Jj) {
  const double ci = std::cos(Ti.theta), si = std::sin(Ti.theta);
  const Eigen::Vector2d d(Tj.x - Ti.x, Tj.y - Ti.y);
  const Eigen::Vector2d t_A(ci * d.x() + si * d.y(), -si * d.x() + ci * d.y());  // Ri^T d
  const double cz = std::cos(Z_inv.theta), sz = std::sin(Z_inv.theta);
  Eigen::Matrix2d Rz;
  Rz << cz, -sz, sz, cz;
  Eigen::Vector3d e;
  e.head<2>() = Rz * t_A + Eigen::Vector2d(Z_inv.x, Z_inv.y);
  e.z() = geometry::normalizeAngle(Z_inv.theta + Tj.theta - Ti.theta);
  if (Ji || Jj) {
    // d t_E / d tj = Rz Ri^T = Rot(theta_z - theta_i); d t_E / d theta_i = -Rz S t_A (S = [0 -1; 1 0]).
    const double c = std::cos(Z_inv.theta - Ti.theta), s = std::sin(Z_inv.theta - Ti.theta);
    Eigen::Matrix2d R;
    R << c, -s, s, c;
    if (Jj) {
      Jj->setZero();
      Jj->topLeftCorner<2, 2>() = R;
      (*Jj)(2, 2) = 1.0;
    }
    if (Ji) {
      Ji->setZero();
      Ji->topLeftCorner<2, 2>() = -R;
      const Eigen::Vector2d St(-t_A.y(), t_A.x());
      Ji->block<2, 1>(0, 2) = -Rz * St;
      (*Ji)(2, 2) = -1.0;
    }
  }
  return e;
}

}  // namespace mapstation::posegraph
