// Analytic Jacobians of the edge errors against central differences: SE(3) through each of the
// three parameterizations (d e / d param = J_body * P), and SE(2).
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "mapstation/geometry/rotation.hpp"
#include "mapstation/posegraph/parameterization.hpp"
#include "mapstation/posegraph/graph.hpp"
#include "mapstation/posegraph/residuals.hpp"

namespace mapstation::posegraph {
namespace {

geometry::Pose3 randomPose(std::mt19937& rng, double angle_scale = 1.0) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Eigen::Vector3d r(angle_scale * u(rng), angle_scale * u(rng), angle_scale * u(rng));
  return geometry::makePose(geometry::rotationFromRodrigues(r), Eigen::Vector3d(3 * u(rng), 3 * u(rng), u(rng)));
}

class Se3JacobianTest : public ::testing::TestWithParam<Parameterization> {};

TEST_P(Se3JacobianTest, MatchesCentralDifferences) {
  const Parameterization p = GetParam();
  std::mt19937 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    const Pose3 Ti = randomPose(rng), Tj = randomPose(rng);
    // Near the optimum (small error) and far from it (large error rotation).
    const Pose3 noise = randomPose(rng, trial % 2 ? 0.05 : 1.2);
    const Pose3 Z = geometry::relativePose(Ti, Tj) * noise;
    const Pose3 Z_inv = Z.inverse();
    const ParameterizedPose xi = parameterize(Ti, p), xj = parameterize(Tj, p);
    Matrix6d Ji, Jj;
    errorSE3(Z_inv, toPose(xi), toPose(xj), &Ji, &Jj);
    const Matrix6d Ai = Ji * perturbationJacobian(xi, p), Aj = Jj * perturbationJacobian(xj, p);
    const double h = 1e-6;
    for (int c = 0; c < 6; ++c) {
      Vector6d d = Vector6d::Zero();
      d[c] = h;
      ParameterizedPose ip = xi, im = xi, jp = xj, jm = xj;
      applyUpdate(ip, d, p);
      applyUpdate(im, -d, p);
      applyUpdate(jp, d, p);
      applyUpdate(jm, -d, p);
      const Vector6d ni = (errorSE3(Z_inv, toPose(ip), toPose(xj)) - errorSE3(Z_inv, toPose(im), toPose(xj))) / (2 * h);
      const Vector6d nj = (errorSE3(Z_inv, toPose(xi), toPose(jp)) - errorSE3(Z_inv, toPose(xi), toPose(jm))) / (2 * h);
      EXPECT_LT((ni - Ai.col(c)).norm(), 1e-6) << parameterizationName(p) << " trial " << trial << " column " << c << " of i";
      EXPECT_LT((nj - Aj.col(c)).norm(), 1e-6) << parameterizationName(p) << " trial " << trial << " column " << c << " of j";
    }
  }
}

INSTANTIATE_TEST_SUITE_P(AllParameterizations, Se3JacobianTest,
                         ::testing::Values(Parameterization::TaitBryan, Parameterization::Quaternion,
                                           Parameterization::Rodrigues),
                         [](const auto& info) {
                           std::string name = parameterizationName(info.param);
                           name.erase(std::remove(name.begin(), name.end(), '-'), name.end());
                           return name;
                         });

TEST(Se3Error, IsZeroAtTheMeasurementAndMatchesG2oQuaternionConvention) {
  std::mt19937 rng(3);
  const Pose3 Ti = randomPose(rng), Tj = randomPose(rng);
  const Pose3 Z = geometry::relativePose(Ti, Tj);
  EXPECT_LT(errorSE3(Z.inverse(), Ti, Tj).norm(), 1e-12);
  // A rotation error of 0.2 rad about z: g2o's error is sin(0.1) on qz (the half angle).
  const Pose3 off = Tj * geometry::makePose(geometry::rotationFromRodrigues(Eigen::Vector3d(0, 0, 0.2)), Eigen::Vector3d(0.5, 0, 0));
  const Vector6d e = errorSE3(Z.inverse(), Ti, off);
  EXPECT_NEAR(e[5], std::sin(0.1), 1e-12);
  EXPECT_NEAR(e[0], 0.5, 1e-12);
}

TEST(Se3Error, PicksTheQuaternionWithNonNegativeW) {
  // A rotation error of 3.5 rad (> pi) is the same as -2.78 rad: w >= 0 keeps |vec| <= 1 and the
  // error continuous, as g2o does.
  const Pose3 I = Pose3::Identity();
  const Pose3 Tj = geometry::makePose(geometry::rotationFromRodrigues(Eigen::Vector3d(0, 0, 3.5)), Eigen::Vector3d::Zero());
  const Vector6d e = errorSE3(I, I, Tj);
  EXPECT_NEAR(e[5], std::sin((3.5 - 2 * M_PI) / 2), 1e-12);
}

TEST(Se2Jacobian, MatchesCentralDifferences) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (int trial = 0; trial < 20; ++trial) {
    const Pose2 Ti(u(rng), u(rng), u(rng)), Tj(u(rng), u(rng), u(rng));
    const Pose2 Z = geometry::relativePose(Ti, Tj) * Pose2(0.1 * u(rng), 0.1 * u(rng), 0.1 * u(rng));
    Eigen::Matrix3d Ji, Jj;
    errorSE2(Z.inverse(), Ti, Tj, &Ji, &Jj);
    const double h = 1e-6;
    for (int c = 0; c < 3; ++c) {
      const auto shifted = [&](Pose2 T, double s) {
        if (c == 0) T.x += s;
        if (c == 1) T.y += s;
        if (c == 2) T.theta += s;
        return T;
      };
      const Eigen::Vector3d ni = (errorSE2(Z.inverse(), shifted(Ti, h), Tj) - errorSE2(Z.inverse(), shifted(Ti, -h), Tj)) / (2 * h);
      const Eigen::Vector3d nj = (errorSE2(Z.inverse(), Ti, shifted(Tj, h)) - errorSE2(Z.inverse(), Ti, shifted(Tj, -h))) / (2 * h);
      EXPECT_LT((ni - Ji.col(c)).norm(), 1e-7) << "trial " << trial << " column " << c;
      EXPECT_LT((nj - Jj.col(c)).norm(), 1e-7) << "trial " << trial << " column " << c;
    }
  }
}

TEST(Parameterization, RoundTripsAndNamesParse) {
  std::mt19937 rng(5);
  for (Parameterization p : {Parameterization::TaitBryan, Parameterization::Quaternion, Parameterization::Rodrigues}) {
    EXPECT_EQ(parameterizationFromName(parameterizationName(p)), p);
    const Pose3 T = randomPose(rng);
    EXPECT_TRUE(toPose(parameterize(T, p)).isApprox(T, 1e-12)) << parameterizationName(p);
  }
  EXPECT_FALSE(parameterizationFromName("euler"));
}

TEST(Parameterization, RodriguesIsRewrappedPastPi) {
  ParameterizedPose x = parameterize(Pose3::Identity(), Parameterization::Rodrigues);
  x.angles = Eigen::Vector3d(0, 0, 3.1);
  x.R = geometry::rotationFromRodrigues(x.angles);
  Vector6d d = Vector6d::Zero();
  d[5] = 0.2;
  applyUpdate(x, d, Parameterization::Rodrigues);
  EXPECT_LE(x.angles.norm(), M_PI + 1e-12);
  EXPECT_TRUE(x.R.isApprox(geometry::rotationFromRodrigues(Eigen::Vector3d(0, 0, 3.3)), 1e-12));
}

}  // namespace
}  // namespace mapstation::posegraph
