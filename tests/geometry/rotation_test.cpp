#include <gtest/gtest.h>

#include <random>

#include "mapstation/geometry/rotation.hpp"

using namespace mapstation::geometry;

namespace {

Eigen::Matrix3d randomRotation(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Quaterniond q(n(rng), n(rng), n(rng), n(rng));
  return q.normalized().toRotationMatrix();
}

void expectNear(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b, double tol) {
  EXPECT_LT((a - b).cwiseAbs().maxCoeff(), tol) << "a=\n" << a << "\nb=\n" << b;
}

}  // namespace

TEST(Rotation, TaitBryanMatchesHdmappingConvention) {
  // R = Rx(om) * Ry(fi) * Rz(ka), written out element by element.
  const TaitBryan a{0.3, -0.4, 1.1};
  const double co = std::cos(a.om), so = std::sin(a.om), cf = std::cos(a.fi), sf = std::sin(a.fi),
               ck = std::cos(a.ka), sk = std::sin(a.ka);
  Eigen::Matrix3d expected;
  expected << cf * ck, -cf * sk, sf,
      co * sk + so * sf * ck, co * ck - so * sf * sk, -so * cf,
      so * sk - co * sf * ck, so * ck + co * sf * sk, co * cf;
  expectNear(rotationFromTaitBryan(a), expected, 1e-15);
}

TEST(Rotation, RoundTripsOnRandomRotations) {
  std::mt19937 rng(42);
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Matrix3d R = randomRotation(rng);
    expectNear(rotationFromTaitBryan(taitBryanFromRotation(R)), R, 1e-12);
    expectNear(rotationFromRodrigues(rodriguesFromRotation(R)), R, 1e-12);
    expectNear(rotationFromQuaternion(quaternionFromRotation(R)), R, 1e-12);
    EXPECT_GE(quaternionFromRotation(R).w(), 0.0);
    EXPECT_LE(rodriguesFromRotation(R).norm(), M_PI + 1e-12);
  }
}

TEST(Rotation, TaitBryanAnglesRoundTripAwayFromGimbalLock) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-M_PI + 1e-3, M_PI - 1e-3), half(-M_PI / 2 + 1e-3, M_PI / 2 - 1e-3);
  for (int i = 0; i < 1000; ++i) {
    const TaitBryan a{u(rng), half(rng), u(rng)};
    const TaitBryan b = taitBryanFromRotation(rotationFromTaitBryan(a));
    EXPECT_NEAR(a.om, b.om, 1e-9);
    EXPECT_NEAR(a.fi, b.fi, 1e-9);
    EXPECT_NEAR(a.ka, b.ka, 1e-9);
  }
}

TEST(Rotation, TaitBryanNearGimbalLock) {
  for (double sign : {1.0, -1.0}) {
    for (double eps : {0.0, 1e-12, 1e-9, 1e-7, 1e-5}) {
      const TaitBryan a{0.7, sign * (M_PI / 2 - eps), -0.2};
      const Eigen::Matrix3d R = rotationFromTaitBryan(a);
      const TaitBryan b = taitBryanFromRotation(R);
      expectNear(rotationFromTaitBryan(b), R, 1e-9);
      EXPECT_NEAR(b.fi, a.fi, 1e-8);
      EXPECT_TRUE(std::isfinite(b.om) && std::isfinite(b.ka));
    }
  }
}

TEST(Rotation, RodriguesNearPi) {
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int i = 0; i < 500; ++i) {
    const Eigen::Vector3d axis = Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
    for (double eps : {0.0, 1e-12, 1e-8, 1e-5, 1e-3, 2e-3}) {
      const double angle = M_PI - eps;
      const Eigen::Matrix3d R = Eigen::AngleAxisd(angle, axis).toRotationMatrix();
      const Eigen::Vector3d r = rodriguesFromRotation(R);
      EXPECT_NEAR(r.norm(), angle, 1e-7);
      expectNear(rotationFromRodrigues(r), R, 1e-9);
      // At exactly pi both axis signs are valid; otherwise the sign must match.
      if (eps > 1e-9) {
        EXPECT_GT(r.normalized().dot(axis), 0.99);
      }
    }
  }
}

TEST(Rotation, RodriguesNearZero) {
  for (double s : {0.0, 1e-15, 1e-10, 1e-7, 1e-4}) {
    const Eigen::Vector3d r(s, -2 * s, 0.5 * s);
    const Eigen::Matrix3d R = rotationFromRodrigues(r);
    EXPECT_TRUE(isRotation(R, 1e-12));
    EXPECT_LT((rodriguesFromRotation(R) - r).norm(), 1e-15 + 1e-9 * s);
  }
}

TEST(Rotation, NearestRotationRepairsLowPrecisionMatrices) {
  std::mt19937 rng(9);
  const Eigen::Matrix3d R = randomRotation(rng);
  Eigen::Matrix3d rounded = R;
  for (int i = 0; i < 9; ++i) rounded.data()[i] = std::round(rounded.data()[i] * 1e5) / 1e5;
  EXPECT_FALSE(isRotation(rounded, 1e-9));
  const Eigen::Matrix3d fixed = nearestRotation(rounded);
  EXPECT_TRUE(isRotation(fixed, 1e-12));
  expectNear(fixed, R, 1e-4);
}

TEST(Rotation, HatVee) {
  const Eigen::Vector3d v(1, -2, 3), w(0.5, 4, -1);
  EXPECT_LT((hat(v) * w - v.cross(w)).norm(), 1e-15);
  EXPECT_LT((vee(hat(v)) - v).norm(), 1e-15);
}
