// The analytic trajectory: derivatives agree with finite differences, the motion is walking-
// like and collision-free in both shipped scenarios, and the path revisits earlier places.
#include <gtest/gtest.h>

#include <cmath>

#include "mapstation/geometry/rotation.hpp"
#include "mapstation/simulation/closed_path.hpp"
#include "mapstation/simulation/scenario.hpp"
#include "mapstation/simulation/trajectory.hpp"
#include "test_data.hpp"

namespace ms = mapstation::simulation;
using Eigen::Vector2d;
using Eigen::Vector3d;

namespace {

ms::Scenario shipped(const std::string& name) { return ms::loadScenario(ms::scenarioPath(ms::findAssetsDir(), name)); }

}  // namespace

TEST(ClosedPath, ArcLengthParameterisationIsExact) {
  ms::PathOptions options;
  options.waypoints = {{0, 0}, {10, 0}, {10, 6}, {0, 6}};
  options.corner_radius = 2.0;
  const ms::ClosedPath path(options);
  // The rounded rectangle is 2 (10 + 6) - 8 r + 2 pi r long; the approximating B-spline runs
  // about h^2 / (6 r) inside each fillet, which shortens it by roughly 2 pi h^2 / (6 r).
  const double rounded = 32.0 - 16.0 + 4.0 * M_PI;
  EXPECT_LT(path.length(), rounded);
  EXPECT_GT(path.length(), rounded - 2.0 * M_PI / 6.0);
  // Starts at the midpoint of segment 0, heading along it.
  EXPECT_LT((path.at(0.0).position - Vector2d(5, 0)).norm(), 1e-9);
  EXPECT_NEAR(path.at(0.0).heading, 0.0, 1e-9);
  const double h = 1e-4;
  for (double s = 0.0; s < path.length(); s += 0.37) {
    const ms::PathPoint p = path.at(s);
    EXPECT_NEAR(p.tangent.norm(), 1.0, 1e-12);
    // Unit speed in s and the second derivative, by central differences.
    const Vector2d d1 = (path.at(s + h).position - path.at(s - h).position) / (2 * h);
    EXPECT_LT((d1 - p.tangent).norm(), 1e-6) << "s = " << s;
    const Vector2d d2 = (path.at(s + h).position - 2 * p.position + path.at(s - h).position) / (h * h);
    EXPECT_LT((d2 - p.curvature_vector).norm(), 2e-3) << "s = " << s;
    EXPECT_LT(std::abs(p.curvature), 1.0 / 2.0 * 1.2);  // about 1 / corner radius at most
  }
  // Periodic: a lap later the path is where it was.
  EXPECT_LT((path.at(3.0).position - path.at(3.0 + path.length()).position).norm(), 1e-9);
}

TEST(ClosedPath, RefusesFilletsThatDoNotFit) {
  ms::PathOptions options;
  options.waypoints = {{0, 0}, {10, 0}, {10, 2}, {0, 2}};
  options.corner_radius = 1.5;  // a 2 m segment cannot hold two 1.5 m fillets
  EXPECT_NE(options.validate().find("too large for the segment from waypoint 1 to 2"), std::string::npos);
  EXPECT_THROW(ms::ClosedPath{options}, std::invalid_argument);
  options.waypoints = {{0, 0}, {10, 0}};
  EXPECT_NE(options.validate().find("at least 3 waypoints"), std::string::npos);
}

TEST(Trajectory, DerivativesMatchFiniteDifferences) {
  const ms::SimulatedTrajectory trajectory(shipped("garage").trajectory);
  const double h = 1e-4;
  for (double t : {0.5, 2.5, 3.7, 6.5, 9.0, 14.2, 21.3, 30.0, 47.7}) {
    const ms::MotionState m = trajectory.state(t);
    const ms::MotionState a = trajectory.state(t - h), b = trajectory.state(t + h);
    const Vector3d v_fd = (b.world_from_body.translation() - a.world_from_body.translation()) / (2 * h);
    EXPECT_LT((v_fd - m.velocity).norm(), 1e-6) << "t = " << t;
    const Vector3d a_fd = (b.velocity - a.velocity) / (2 * h);
    EXPECT_LT((a_fd - m.acceleration).norm(), 1e-4) << "t = " << t;
    // Body rate: R(t-h)^T R(t+h) = Exp(2 h omega) to second order.
    const Eigen::Matrix3d dR = a.world_from_body.linear().transpose() * b.world_from_body.linear();
    const Vector3d w_fd = mapstation::geometry::rodriguesFromRotation(dR) / (2 * h);
    EXPECT_LT((w_fd - m.angular_velocity).norm(), 1e-6) << "t = " << t;
  }
}

TEST(Trajectory, StandsStillThenWalks) {
  const ms::SimulatedTrajectory trajectory(shipped("garage").trajectory);
  const ms::MotionState start = trajectory.state(0.0), later = trajectory.state(1.99);
  EXPECT_EQ(start.velocity.norm(), 0.0);
  EXPECT_EQ(later.angular_velocity.norm(), 0.0);
  EXPECT_TRUE(start.world_from_body.isApprox(later.world_from_body));
  EXPECT_NEAR(trajectory.state(20.0).velocity.norm(), 1.0, 0.05);  // walking speed (bumps add ~1 %)
  EXPECT_NEAR(trajectory.state(0.0).world_from_body.translation().z(), 1.0, 0.02);
}

// Walking dynamics and clearance, for every shipped scenario over a 60 s session.
class ShippedScenario : public ::testing::TestWithParam<std::string> {};

TEST_P(ShippedScenario, IsRealisticAndCollisionFree) {
  const ms::Scenario scenario = shipped(GetParam());
  const ms::SimulatedTrajectory trajectory(scenario.trajectory);
  const ms::TrajectoryLimits limits = ms::measureLimits(trajectory, 60.0, 0.01);
  EXPECT_LE(limits.max_speed, 1.05);
  EXPECT_GT(limits.max_speed, 0.95);
  EXPECT_LE(limits.max_acceleration, 0.5);
  EXPECT_LE(limits.max_yaw_rate, 45.0 * M_PI / 180.0);
  EXPECT_LE(limits.max_angular_rate, 45.0 * M_PI / 180.0);
  EXPECT_LE(limits.max_roll, 2.0 * M_PI / 180.0);
  EXPECT_LE(limits.max_pitch, 2.0 * M_PI / 180.0);
  EXPECT_GT(limits.max_pitch, 0.1 * M_PI / 180.0);  // the floor is not perfectly flat
  EXPECT_GT(limits.distance, 50.0);
  const ms::World world = ms::loadWorld(scenario.world_file);
  const ms::ClearanceReport clearance = ms::measureClearance(world, trajectory, 0.1);
  EXPECT_GE(clearance.min_clearance, scenario.clearance)
      << "near \"" << clearance.nearest << "\" at s = " << clearance.at_distance;
}

TEST_P(ShippedScenario, RevisitsEarlierPlacesWithinAMinute) {
  const ms::SimulatedTrajectory trajectory(ms::TrajectoryOptions(shipped(GetParam()).trajectory));
  // Some pose after 30 s comes within 1 m of a pose at least 20 s older: a loop to close.
  double best = 1e9;
  for (double t1 = 30.0; t1 <= 60.0; t1 += 0.5) {
    const Vector3d p1 = trajectory.state(t1).world_from_body.translation();
    for (double t0 = 0.0; t0 <= t1 - 20.0; t0 += 0.5) {
      best = std::min(best, (trajectory.state(t0).world_from_body.translation() - p1).norm());
    }
  }
  EXPECT_LT(best, 1.0);
}

INSTANTIATE_TEST_SUITE_P(Assets, ShippedScenario, ::testing::Values("garage", "warehouse"));

TEST(Trajectory, ScenarioThatRunsIntoAPillarIsDetected) {
  const ms::Scenario scenario = ms::loadScenario(mapstation::test::testDataFile("simulation/collision_scenario.json"));
  const ms::World world = ms::loadWorld(scenario.world_file);
  const ms::ClearanceReport clearance = ms::measureClearance(world, ms::SimulatedTrajectory(scenario.trajectory));
  EXPECT_LT(clearance.min_clearance, 0.3);
  EXPECT_EQ(clearance.nearest, "pillar");
}
