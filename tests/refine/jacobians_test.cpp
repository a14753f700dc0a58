// The hand-written Jacobians of the refinement against central differences: the relative-pose
// prior (both ends) and the point-to-bucket term, with left perturbations T <- exp(delta) T.
#include <gtest/gtest.h>

#include "mapstation/refine/point_to_bucket.hpp"
#include "mapstation/refine/relative_pose_residual.hpp"

namespace mr = mapstation::refine;
using mapstation::geometry::poseFromRodrigues;
using mapstation::geometry::Pose3;
using mapstation::geometry::se3Exp;
using mapstation::geometry::Vector6d;

namespace {

template <typename F>
Eigen::MatrixXd numericJacobian(F f, int rows, double h = 1e-6) {
  Eigen::MatrixXd J(rows, 6);
  for (int k = 0; k < 6; ++k) {
    Vector6d d = Vector6d::Zero();
    d[k] = h;
    J.col(k) = (f(d) - f(-d)) / (2.0 * h);
  }
  return J;
}

}  // namespace

TEST(RelativePoseResidual, IsZeroAtTheMeasurementAndMatchesTheLog) {
  const Pose3 a = poseFromRodrigues({1, 2, 0.5}, {0.1, -0.2, 0.7});
  const Pose3 b = poseFromRodrigues({3, 1, 0.2}, {-0.1, 0.3, 1.2});
  EXPECT_LT(mr::relativePoseResidual(a, b, a.inverse() * b).norm(), 1e-12);
  const Pose3 z = poseFromRodrigues({0.1, 0, 0}, {0, 0, 0});
  const Vector6d r = mr::relativePoseResidual(a, b, a.inverse() * b * z);
  EXPECT_NEAR(r[0], -0.1, 1e-12);
  EXPECT_LT(r.tail<5>().norm(), 1e-12);
}

TEST(RelativePoseResidual, AdjointMovesATwistThroughAPose) {
  const Pose3 T = poseFromRodrigues({1, -2, 3}, {0.4, 0.1, -0.9});
  Vector6d xi;
  xi << 0.01, -0.02, 0.03, 0.002, -0.001, 0.003;
  const Pose3 lhs = T * se3Exp(xi) * T.inverse();
  const Pose3 rhs = se3Exp(mr::adjoint(T) * xi);
  EXPECT_LT((lhs.matrix() - rhs.matrix()).norm(), 1e-12);
}

TEST(RelativePoseResidual, JacobiansMatchCentralDifferences) {
  const Pose3 a = poseFromRodrigues({1, 2, 0.5}, {0.1, -0.2, 0.7});
  const Pose3 b = poseFromRodrigues({3, 1, 0.2}, {-0.1, 0.3, 1.2});
  // A measurement off by a few centimetres and a degree: the residual of a prior in use.
  const Pose3 z = a.inverse() * b * poseFromRodrigues({0.05, -0.03, 0.02}, {0.01, 0.015, -0.008});
  const mr::RelativePoseLinearization lin = mr::linearizeRelativePose(a, b, z);
  const Eigen::MatrixXd Jf =
      numericJacobian([&](const Vector6d& d) { return mr::relativePoseResidual(se3Exp(d) * a, b, z); }, 6);
  const Eigen::MatrixXd Jt =
      numericJacobian([&](const Vector6d& d) { return mr::relativePoseResidual(a, se3Exp(d) * b, z); }, 6);
  // First-order inverse right Jacobian: exact up to O(|r|^2) ~ 1e-3 relative here.
  EXPECT_LT((lin.jacobian_from - Jf).norm(), 2e-3 * Jf.norm());
  EXPECT_LT((lin.jacobian_to - Jt).norm(), 2e-3 * Jt.norm());
  // At the measurement the approximation is exact.
  const mr::RelativePoseLinearization at = mr::linearizeRelativePose(a, b, a.inverse() * b);
  const Eigen::MatrixXd Jt0 = numericJacobian(
      [&](const Vector6d& d) { return mr::relativePoseResidual(a, se3Exp(d) * b, a.inverse() * b); }, 6);
  EXPECT_LT((at.jacobian_to - Jt0).norm(), 1e-7);
}

TEST(PointToBucket, JacobianMatchesCentralDifferences) {
  const Pose3 T = poseFromRodrigues({4, -1, 2}, {0.3, -0.4, 1.1});
  const Eigen::Vector3d p(2.5, -0.7, 0.4), mean(1.0, 2.0, 3.0);
  const Eigen::MatrixXd numeric =
      numericJacobian([&](const Vector6d& d) { return Eigen::Vector3d((se3Exp(d) * T) * p - mean); }, 3);
  EXPECT_LT((mr::pointToBucketJacobian(T * p) - numeric).norm(), 1e-7);
}
