// The SO(3) right Jacobian against central differences of Log(Exp(phi)^T Exp(phi + h e_i)) / h,
// from tiny angles (the Taylor branch and both sides of its threshold) to nearly pi.
#include <gtest/gtest.h>

#include "mapstation/geometry/rotation.hpp"
#include "mapstation/geometry/so3_jacobians.hpp"

using namespace mapstation::geometry;

namespace {

// Column i: d/dh Log(Exp(phi)^T Exp(phi + h e_i)) at h = 0, by central differences.
Eigen::Matrix3d numericRightJacobian(const Eigen::Vector3d& phi, double h) {
  const Eigen::Matrix3d R_inv = rotationFromRodrigues(phi).transpose();
  Eigen::Matrix3d J;
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d e = h * Eigen::Vector3d::Unit(i);
    const Eigen::Vector3d plus = rodriguesFromRotation(R_inv * rotationFromRodrigues(phi + e));
    const Eigen::Vector3d minus = rodriguesFromRotation(R_inv * rotationFromRodrigues(phi - e));
    J.col(i) = (plus - minus) / (2.0 * h);
  }
  return J;
}

}  // namespace

TEST(So3RightJacobian, MatchesNumericDifferencesFromTinyToLargeAngles) {
  const Eigen::Vector3d axis = Eigen::Vector3d(0.3, -0.5, 0.8).normalized();
  for (const double angle : {0.0, 1e-9, 3e-6, 9.9e-6, 1.01e-5, 1e-3, 0.1, 0.7, 1.5, 2.5, 3.0}) {
    const Eigen::Vector3d phi = angle * axis;
    const Eigen::Matrix3d analytic = so3RightJacobian(phi);
    const Eigen::Matrix3d numeric = numericRightJacobian(phi, 1e-6);
    EXPECT_LT((analytic - numeric).cwiseAbs().maxCoeff(), 1e-7) << "angle " << angle << "\nanalytic\n"
                                                                 << analytic << "\nnumeric\n" << numeric;
  }
}

TEST(So3RightJacobian, IsTheIdentityAtZeroAndContinuousAtTheSeriesThreshold) {
  EXPECT_TRUE(so3RightJacobian(Eigen::Vector3d::Zero()).isIdentity(0.0));
  // Just below and above |phi| = 1e-5 the series and the closed form agree to rounding.
  const Eigen::Vector3d axis = Eigen::Vector3d(-0.2, 0.9, 0.4).normalized();
  const Eigen::Matrix3d below = so3RightJacobian((1e-5 * (1.0 - 1e-9)) * axis);
  const Eigen::Matrix3d above = so3RightJacobian((1e-5 * (1.0 + 1e-9)) * axis);
  EXPECT_LT((below - above).cwiseAbs().maxCoeff(), 1e-10);
}

TEST(So3RightJacobian, MapsTheRotationVectorToItself) {
  // Jr(phi) phi = phi: [phi]x phi = 0.
  for (const double angle : {1e-7, 0.4, 2.9}) {
    const Eigen::Vector3d phi = angle * Eigen::Vector3d(1.0, 2.0, -0.5).normalized();
    EXPECT_LT((so3RightJacobian(phi) * phi - phi).norm(), 1e-15 + 1e-14 * angle);
  }
}
