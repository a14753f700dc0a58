// The drift model of odometry edges: information values for known motions, the refusals of
// validate(), and the chain of edges built from a session's pose set.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "mapstation/session/odometry_edges.hpp"

namespace mapstation::session {
namespace {

Pose3 translation(double x, double y, double z) { return geometry::makePose(Eigen::Matrix3d::Identity(), {x, y, z}); }

Pose3 yaw(double angle) {
  return geometry::makePose(Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ()).toRotationMatrix(), Eigen::Vector3d::Zero());
}

void expectDiagonal(const Matrix6d& info, double translation_variance, double rotation_variance) {
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(info(i, i) * translation_variance, 1.0, 1e-12) << "row " << i;
  for (int i = 3; i < 6; ++i) EXPECT_NEAR(info(i, i) * rotation_variance, 1.0, 1e-12) << "row " << i;
  Matrix6d off = info;
  off.diagonal().setZero();
  EXPECT_TRUE(off.isZero(0.0)) << info;
}

TEST(OdometryDriftModel, DefaultsAreAboutOnePercentOfTheDistance) {
  const OdometryDriftModel m;
  EXPECT_EQ(m.validate(), "");
  EXPECT_DOUBLE_EQ(m.translation_per_metre, 0.01);
  EXPECT_GT(m.translation_floor, 0.0);
  EXPECT_GT(m.rotation_floor, 0.0);
  EXPECT_EQ(m.summary().find("1 %/m"), 0u) << m.summary();
}

TEST(OdometryDriftModel, StandingStillGivesTheFloors) {
  const OdometryDriftModel m;
  expectDiagonal(odometryInformation(Pose3::Identity(), m), m.translation_floor * m.translation_floor,
                 m.rotation_floor * m.rotation_floor);
  // 5 mm and 0.001 rad: 40000 and 1e6, far below what a registration's JᵀJ claims.
  EXPECT_NEAR(odometryInformation(Pose3::Identity(), m)(0, 0), 40000.0, 1e-6);
  EXPECT_NEAR(odometryInformation(Pose3::Identity(), m)(5, 5), 1e6, 1e-4);
}

TEST(OdometryDriftModel, TranslationGrowsWithTheDistanceTravelled) {
  OdometryDriftModel m;
  m.translation_per_metre = 0.01;
  m.rotation_per_metre = 0.0002;
  m.rotation_per_radian = 0.01;
  m.translation_floor = 0.005;
  m.rotation_floor = 0.002;
  // 10 m (3-4-0 direction scaled): σt² = 0.005² + 0.1², σr² = 0.002² + 0.002².
  const Matrix6d info = odometryInformation(translation(6.0, 8.0, 0.0), m);
  expectDiagonal(info, 0.005 * 0.005 + 0.1 * 0.1, 0.002 * 0.002 + 0.002 * 0.002);
  EXPECT_NEAR(info(0, 0), 1.0 / 0.010025, 1e-9);  // about 10 cm: 1 % of 10 m
  // Twice the distance: the translation sigma about doubles, the information about quarters.
  const Matrix6d longer = odometryInformation(translation(0.0, 0.0, 20.0), m);
  EXPECT_NEAR(longer(2, 2), 1.0 / (0.005 * 0.005 + 0.2 * 0.2), 1e-9);
}

TEST(OdometryDriftModel, RotationGrowsWithTheAngleTurned) {
  OdometryDriftModel m;
  m.rotation_per_radian = 0.02;
  m.rotation_floor = 0.001;
  const Matrix6d info = odometryInformation(yaw(0.5), m);
  expectDiagonal(info, m.translation_floor * m.translation_floor, 0.001 * 0.001 + 0.01 * 0.01);
  // The sign of the turn does not matter.
  EXPECT_TRUE(odometryInformation(yaw(-0.5), m).isApprox(info, 1e-12));
}

TEST(OdometryDriftModel, ValidateRefusesNegativeNonFiniteAndZeroFloors) {
  const auto problem = [](auto change) {
    OdometryDriftModel m;
    change(m);
    return m.validate();
  };
  EXPECT_NE(problem([](OdometryDriftModel& m) { m.translation_per_metre = -0.01; }).find("translation_per_metre"),
            std::string::npos);
  EXPECT_NE(problem([](OdometryDriftModel& m) { m.rotation_per_metre = std::nan(""); }).find("rotation_per_metre"),
            std::string::npos);
  EXPECT_NE(problem([](OdometryDriftModel& m) { m.rotation_per_radian = INFINITY; }).find("rotation_per_radian"),
            std::string::npos);
  EXPECT_NE(problem([](OdometryDriftModel& m) { m.translation_floor = 0.0; }).find("translation_floor"),
            std::string::npos);
  EXPECT_NE(problem([](OdometryDriftModel& m) { m.rotation_floor = -1.0; }).find("rotation_floor"), std::string::npos);
  EXPECT_EQ(problem([](OdometryDriftModel& m) { m.translation_per_metre = 0.0; }), "");  // floors keep it finite
  OdometryDriftModel bad;
  bad.translation_floor = 0.0;
  EXPECT_THROW(odometryInformation(Pose3::Identity(), bad), std::invalid_argument);
  EXPECT_THROW(odometryEdgeChain(Session{}, PoseSet::Odometry, bad), std::invalid_argument);
}

TEST(OdometryEdgeChain, LinksConsecutiveScansWithPosesAndBreaksAtAGap) {
  Session s;
  for (int i = 0; i < 5; ++i) {
    Scan scan;
    scan.id = 100 + i;
    scan.file = "scan" + std::to_string(i) + ".pcd";
    if (i != 2) scan.odometry = translation(2.0 * i, 0.0, 0.0) * yaw(0.1 * i);
    scan.initial = translation(0.0, 1.0 * i, 0.0);  // another set: not used for the chain
    s.scans.push_back(scan);
  }
  const OdometryDriftModel model;
  const std::vector<PoseGraphEdge> edges = odometryEdgeChain(s, PoseSet::Odometry, model);
  ASSERT_EQ(edges.size(), 2u);  // 100-101 and 103-104; nothing jumps over scan 102
  EXPECT_EQ(edges[0].from, 100);
  EXPECT_EQ(edges[0].to, 101);
  EXPECT_EQ(edges[1].from, 103);
  EXPECT_EQ(edges[1].to, 104);
  for (const PoseGraphEdge& e : edges) {
    EXPECT_EQ(e.kind, "odometry");
    const Pose3 expected = geometry::relativePose(*s.findScan(e.from)->odometry, *s.findScan(e.to)->odometry);
    EXPECT_TRUE(e.measurement.isApprox(expected, 1e-12));
    EXPECT_TRUE(e.information.isApprox(odometryInformation(e.measurement, model), 1e-12));
  }
  // Scan 104 is 2 m from scan 103 (seen from 103, the step is turned by its heading).
  EXPECT_NEAR(edges[1].measurement.translation().norm(), 2.0, 1e-12);
  EXPECT_EQ(odometryEdgeChain(s, PoseSet::Initial).size(), 4u);
  EXPECT_TRUE(odometryEdgeChain(s, PoseSet::Refined).empty());
}

}  // namespace
}  // namespace mapstation::session
