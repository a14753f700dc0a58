// The residual Jacobians of the three methods against central differences of the residual under
// the right perturbation T * exp(delta).
#include <gtest/gtest.h>

#include "garage_scan.hpp"
#include "mapstation/registration/residuals.hpp"

namespace reg = mapstation::registration;
using mapstation::geometry::Pose3;
using mapstation::geometry::se3Exp;
using mapstation::geometry::Vector6d;

namespace {

template <int Rows, typename F>
Eigen::Matrix<double, Rows, 6> numericJacobian(const Pose3& T, const F& residual) {
  Eigen::Matrix<double, Rows, 6> J;
  const double h = 1e-6;
  for (int k = 0; k < 6; ++k) {
    Vector6d d = Vector6d::Zero();
    d(k) = h;
    J.col(k) = (residual(Pose3(T * se3Exp(d))) - residual(Pose3(T * se3Exp(-d)))) / (2 * h);
  }
  return J;
}

const Pose3 kT = mapstation::test::randomPose(25.0, 1.5, 7);
const Eigen::Vector3d kP(2.0, -1.0, 0.5), kQ(1.5, 0.2, 0.9);

}  // namespace

TEST(RegistrationResiduals, PointToPointJacobianMatchesNumeric) {
  reg::Matrix36d J;
  reg::pointToPointResidual(kT, kP, kQ, &J);
  const auto numeric = numericJacobian<3>(kT, [](const Pose3& T) { return reg::pointToPointResidual(T, kP, kQ); });
  EXPECT_LT((J - numeric).cwiseAbs().maxCoeff(), 1e-7);
}

TEST(RegistrationResiduals, PointToPlaneJacobianMatchesNumeric) {
  const Eigen::Vector3d n = Eigen::Vector3d(0.3, -0.5, 0.8).normalized();
  reg::Matrix16d J;
  reg::pointToPlaneResidual(kT, kP, kQ, n, &J);
  const auto numeric = numericJacobian<1>(kT, [&](const Pose3& T) {
    return Eigen::Matrix<double, 1, 1>(reg::pointToPlaneResidual(T, kP, kQ, n));
  });
  EXPECT_LT((J - numeric).cwiseAbs().maxCoeff(), 1e-7);
}

TEST(RegistrationResiduals, NdtJacobianMatchesNumeric) {
  Eigen::Matrix3d L;
  L << 3.0, 0.2, -0.1, 0.0, 1.5, 0.4, 0.0, 0.0, 10.0;
  reg::Matrix36d J;
  reg::ndtResidual(kT, kP, kQ, L, &J);
  const auto numeric = numericJacobian<3>(kT, [&](const Pose3& T) { return reg::ndtResidual(T, kP, kQ, L); });
  EXPECT_LT((J - numeric).cwiseAbs().maxCoeff(), 1e-6);
  // |r|^2 is the Mahalanobis distance with Sigma^-1 = L^T L.
  const Eigen::Vector3d d = kT * kP - kQ;
  EXPECT_NEAR(reg::ndtResidual(kT, kP, kQ, L).squaredNorm(), d.dot(L.transpose() * L * d), 1e-9);
}
