#include <gtest/gtest.h>

#include <random>

#include "mapstation/geometry/se2.hpp"

using namespace mapstation::geometry;

TEST(SE2, NormalizeAngle) {
  EXPECT_NEAR(normalizeAngle(3 * M_PI), M_PI, 1e-12);
  EXPECT_NEAR(normalizeAngle(-M_PI), M_PI, 1e-12);
  EXPECT_NEAR(normalizeAngle(-3 * M_PI / 2), M_PI / 2, 1e-12);
  EXPECT_NEAR(normalizeAngle(0.1), 0.1, 1e-15);
}

TEST(SE2, ComposeInverseRelativeAndMatrices) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-5, 5), a(-M_PI, M_PI);
  for (int i = 0; i < 500; ++i) {
    const Pose2 p(u(rng), u(rng), a(rng)), q(u(rng), u(rng), a(rng));
    const Pose2 pq = p * q;
    EXPECT_LT((pq.matrix() - p.matrix() * q.matrix()).cwiseAbs().maxCoeff(), 1e-12);
    const Pose2 id = p * p.inverse();
    EXPECT_NEAR(id.x, 0, 1e-12);
    EXPECT_NEAR(id.y, 0, 1e-12);
    EXPECT_NEAR(id.theta, 0, 1e-12);
    const Pose2 r = relativePose(p, pq);
    EXPECT_NEAR(r.x, q.x, 1e-9);
    EXPECT_NEAR(r.y, q.y, 1e-9);
    EXPECT_NEAR(normalizeAngle(r.theta - q.theta), 0, 1e-12);
    const Pose2 back = Pose2::fromPose3(p.toPose3());
    EXPECT_NEAR(back.x, p.x, 1e-12);
    EXPECT_NEAR(normalizeAngle(back.theta - p.theta), 0, 1e-12);
    const Pose2 m = Pose2::fromMatrix(p.matrix());
    EXPECT_NEAR(m.y, p.y, 1e-12);
    const Eigen::Vector2d pt(u(rng), u(rng));
    EXPECT_LT((p * pt - (p.matrix() * pt.homogeneous()).head<2>()).norm(), 1e-12);
  }
}

TEST(SE2, ExpLog) {
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> u(-5, 5), a(-M_PI + 1e-6, M_PI - 1e-6);
  for (int i = 0; i < 500; ++i) {
    const Eigen::Vector3d xi(u(rng), u(rng), a(rng));
    EXPECT_LT((se2Log(se2Exp(xi)) - xi).norm(), 1e-9);
  }
  const Eigen::Vector3d tiny(1.0, 2.0, 1e-12);
  EXPECT_LT((se2Log(se2Exp(tiny)) - tiny).norm(), 1e-12);
}
