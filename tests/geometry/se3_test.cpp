#include <gtest/gtest.h>

#include <random>

#include "mapstation/geometry/se3.hpp"

using namespace mapstation::geometry;

namespace {

Pose3 randomPose(std::mt19937& rng, double angle_scale = 1.0) {
  std::normal_distribution<double> n(0.0, 1.0);
  Vector6d xi;
  for (int i = 0; i < 6; ++i) xi[i] = n(rng) * (i < 3 ? 10.0 : angle_scale);
  return se3Exp(xi);
}

double poseDistance(const Pose3& a, const Pose3& b) {
  return (a.matrix() - b.matrix()).cwiseAbs().maxCoeff();
}

}  // namespace

TEST(SE3, ExpLogRoundTrip) {
  std::mt19937 rng(1);
  for (int i = 0; i < 2000; ++i) {
    const Pose3 T = randomPose(rng);
    EXPECT_TRUE(isValidPose(T, 1e-12));
    EXPECT_LT(poseDistance(se3Exp(se3Log(T)), T), 1e-9);
  }
}

TEST(SE3, LogOfSmallMotionIsTheTangent) {
  Vector6d xi;
  xi << 0.1, -0.2, 0.3, 1e-9, -2e-9, 3e-9;
  EXPECT_LT((se3Log(se3Exp(xi)) - xi).norm(), 1e-14);
}

TEST(SE3, ExpLogNearPi) {
  Vector6d xi;
  xi << 1.0, 2.0, -3.0, 0.0, 0.0, M_PI - 1e-7;
  EXPECT_LT(poseDistance(se3Exp(se3Log(se3Exp(xi))), se3Exp(xi)), 1e-6);
}

TEST(SE3, ExpIsTheGroupExponential) {
  // exp of a pure rotation about z through a translation tangent gives a circular arc:
  // xi = (v, 0, 0, 0, 0, w) moves along an arc of radius v / w.
  Vector6d xi;
  xi << 1.0, 0.0, 0.0, 0.0, 0.0, M_PI;
  const Pose3 T = se3Exp(xi);
  EXPECT_NEAR(T.translation().x(), 0.0, 1e-12);
  EXPECT_NEAR(T.translation().y(), 2.0 / M_PI, 1e-12);
}

TEST(SE3, RelativePoseComposes) {
  std::mt19937 rng(2);
  for (int i = 0; i < 200; ++i) {
    const Pose3 T1 = randomPose(rng), T2 = randomPose(rng);
    const Pose3 T12 = relativePose(T1, T2);
    EXPECT_LT(poseDistance(T1 * T12, T2), 1e-9);
    EXPECT_LT(poseDistance(relativePose(T2, T1), T12.inverse()), 1e-9);
  }
}

TEST(SE3, ParameterizationsAgree) {
  std::mt19937 rng(5);
  for (int i = 0; i < 200; ++i) {
    const Pose3 T = randomPose(rng);
    const Eigen::Vector3d t = T.translation();
    EXPECT_LT(poseDistance(poseFromTaitBryan(t, taitBryanFromRotation(T.linear())), T), 1e-12);
    EXPECT_LT(poseDistance(poseFromQuaternion(t, quaternionFromRotation(T.linear())), T), 1e-12);
    EXPECT_LT(poseDistance(poseFromRodrigues(t, rodriguesFromRotation(T.linear())), T), 1e-12);
  }
}

TEST(SE3, InvalidPoses) {
  Pose3 T = Pose3::Identity();
  T(0, 3) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(isValidPose(T));
  Pose3 S = Pose3::Identity();
  S.linear() *= 1.1;
  EXPECT_FALSE(isValidPose(S));
  EXPECT_TRUE(isValidPose(orthonormalized(S)));
}
