// The ICP's residual Jacobians against numeric differences, and the registration itself from
// perturbed guesses against a known pose.
#include "mapstation/odometry/scan_to_map_icp.hpp"

#include <gtest/gtest.h>

#include "mapstation/odometry/icp_residuals.hpp"
#include "synthetic_lidar_world.hpp"

namespace mapstation::odometry {
namespace {

using geometry::Pose3;
using geometry::Vector6d;

const Pose3 kPose = geometry::poseFromRodrigues(Eigen::Vector3d(1.0, -2.0, 0.5), Eigen::Vector3d(0.3, -0.2, 1.1));

TEST(IcpResiduals, PointToPlaneJacobianMatchesNumericDifferences) {
  const Eigen::Vector3d p(2.0, -1.0, 0.7);
  LocalPlane plane;
  plane.centroid = Eigen::Vector3d(0.5, 0.2, -0.3);
  plane.normal = Eigen::Vector3d(0.3, -0.5, 0.8).normalized();
  RowJacobian J;
  const double r0 = pointToPlaneResidual(kPose, p, plane, &J);
  constexpr double h = 1e-6;
  for (int j = 0; j < 6; ++j) {
    const Vector6d d = Vector6d::Unit(j) * h;
    const double plus = pointToPlaneResidual(kPose * geometry::se3Exp(d), p, plane);
    const double minus = pointToPlaneResidual(kPose * geometry::se3Exp(-d), p, plane);
    EXPECT_NEAR(J(0, j), (plus - minus) / (2 * h), 1e-7) << "column " << j;
  }
  EXPECT_NEAR(r0, plane.normal.dot(kPose * p - plane.centroid), 1e-15);
}

TEST(IcpResiduals, PointToPointJacobianMatchesNumericDifferences) {
  const Eigen::Vector3d p(-0.4, 3.0, 1.5), q(0.1, 0.2, 0.3);
  PointJacobian J;
  pointToPointResidual(kPose, p, q, &J);
  constexpr double h = 1e-6;
  for (int j = 0; j < 6; ++j) {
    const Vector6d d = Vector6d::Unit(j) * h;
    const Eigen::Vector3d numeric = (pointToPointResidual(kPose * geometry::se3Exp(d), p, q) -
                                     pointToPointResidual(kPose * geometry::se3Exp(-d), p, q)) /
                                    (2 * h);
    EXPECT_LT((J.col(j) - numeric).norm(), 1e-7) << "column " << j;
  }
}

TEST(IcpResiduals, PlaneFitAcceptsPlanesAndRejectsLines) {
  const Eigen::Vector3d on_plane[5] = {{0, 0, 1}, {1, 0, 1.001}, {0, 1, 0.999}, {1, 1, 1}, {0.5, 0.5, 1}};
  const auto plane = fitLocalPlane(on_plane, 5, 0.1);
  ASSERT_TRUE(plane.has_value());
  EXPECT_NEAR(std::abs(plane->normal.z()), 1.0, 1e-3);
  const Eigen::Vector3d on_line[4] = {{0, 0, 0}, {1, 0, 0}, {2, 0.001, 0}, {3, 0, 0.001}};
  EXPECT_FALSE(fitLocalPlane(on_line, 4, 0.1).has_value());
  const Eigen::Vector3d blob[4] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  EXPECT_FALSE(fitLocalPlane(blob, 4, 0.1).has_value());
  EXPECT_FALSE(fitLocalPlane(blob, 2, 0.1).has_value());
}

TEST(IcpResiduals, GemanMcClureWeightFallsOffBeyondTheScale) {
  using mapstation::geometry::RobustKernelType;
  using mapstation::geometry::robustRho;
  using mapstation::geometry::robustWeight;
  EXPECT_DOUBLE_EQ(robustWeight(RobustKernelType::GemanMcClure, 0.1, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(robustWeight(RobustKernelType::GemanMcClure, 0.1, 0.01), 0.25);
  EXPECT_LT(robustWeight(RobustKernelType::GemanMcClure, 0.1, 1.0), 1e-4);
  // The odometry's numbers before the kernels were shared, to the bit: w = c^4 / (c^2 + s)^2 and
  // the half cost 0.5 c^2 s / (c^2 + s).
  for (double c : {0.1, 0.3, 1.7}) {
    for (double s : {1e-6, 0.004, 0.09, 0.5, 12.0}) {
      const double c2 = c * c, d = c2 + s;
      EXPECT_EQ(robustWeight(RobustKernelType::GemanMcClure, c, s), (c2 * c2) / (d * d));
      EXPECT_EQ(0.5 * robustRho(RobustKernelType::GemanMcClure, c, s), 0.5 * c2 * s / (c2 + s));
    }
  }
}

class ScanToMapIcpTest : public ::testing::Test {
 protected:
  void SetUp() override {
    test::SpinningLidar lidar;
    std::mt19937 rng(9);
    const auto reference = test::simulateScan(world_, lidar, test::roomWalkPose, 3.0, false, rng);
    std::vector<Eigen::Vector3d> world_points;
    for (const auto& p : reference.points) world_points.push_back(reference.end_pose * p);
    map_.insert(world_points);
    // The scan to register: 0.3 s later, another noise draw, thinned like the odometry does.
    const auto scan = test::simulateScan(world_, lidar, test::roomWalkPose, 3.3, false, rng);
    truth_ = scan.end_pose;
    for (std::size_t i = 0; i < scan.points.size(); i += 5) source_.push_back(scan.points[i]);
  }
  test::BoxWorld world_ = test::pillarRoom();
  VoxelHashMap map_{0.3, 20};
  std::vector<Eigen::Vector3d> source_;
  Pose3 truth_;
};

TEST_F(ScanToMapIcpTest, RecoversThePoseFromPerturbedGuesses) {
  ScanToMapIcpOptions options;
  options.max_correspondence_distance = 0.6;
  options.kernel_scale = 0.1;
  std::mt19937 rng(4);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int trial = 0; trial < 5; ++trial) {
    Vector6d offset;
    for (int j = 0; j < 3; ++j) offset(j) = 0.15 * n(rng);      // ~15 cm
    for (int j = 3; j < 6; ++j) offset(j) = 0.04 * n(rng);      // ~2.3 degrees
    const ScanToMapIcpResult r = alignScanToMap(source_, map_, truth_ * geometry::se3Exp(offset), options);
    ASSERT_TRUE(r.ok) << r.message;
    EXPECT_TRUE(r.converged);
    const auto error = test::poseError(r.pose, truth_);
    EXPECT_LT(error.translation, 0.005) << "trial " << trial;
    EXPECT_LT(error.rotation_deg, 0.05) << "trial " << trial;
    EXPECT_GT(r.fitness, 0.8);  // the rest sit on single sparse scan lines, left out on purpose
    EXPECT_LT(r.score, r.initial_score);
    EXPECT_TRUE(geometry::isValidPose(r.pose));
  }
}

TEST_F(ScanToMapIcpTest, ThreadedLinearizationGivesTheSameResult) {
  ScanToMapIcpOptions options;
  options.max_correspondence_distance = 0.6;
  const Pose3 guess = truth_ * geometry::se3Exp((Vector6d() << 0.1, -0.05, 0.02, 0.01, 0.0, -0.02).finished());
  const auto serial = alignScanToMap(source_, map_, guess, options);
  options.threads = 2;
  const auto threaded = alignScanToMap(source_, map_, guess, options);
  ASSERT_TRUE(serial.ok && threaded.ok);
  EXPECT_EQ(threaded.threads_used, 2);
  EXPECT_EQ(serial.correspondences, threaded.correspondences);
  EXPECT_TRUE(serial.pose.isApprox(threaded.pose, 1e-8));
  EXPECT_TRUE(serial.hessian.isApprox(threaded.hessian, 1e-8));
}

TEST_F(ScanToMapIcpTest, InformationIsTheScaledHessian) {
  ScanToMapIcpOptions options;
  options.max_correspondence_distance = 0.6;
  const auto r = alignScanToMap(source_, map_, truth_, options);
  ASSERT_TRUE(r.ok);
  EXPECT_GE(r.residual_variance, 1e-6);
  EXPECT_TRUE(r.information.isApprox(r.hessian / r.residual_variance));
  // Noise-free scans sampled differently: residual std at the sampling level, well under 2 cm.
  EXPECT_LT(std::sqrt(r.residual_variance), 0.02);
}

TEST_F(ScanToMapIcpTest, FailsCleanlyWithoutOverlap) {
  ScanToMapIcpOptions options;
  options.max_correspondence_distance = 0.5;
  Pose3 far_away = truth_;
  far_away.translation() += Eigen::Vector3d(100.0, 0.0, 0.0);
  const auto r = alignScanToMap(source_, map_, far_away, options);
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.correspondences, 0u);
  EXPECT_NE(r.message.find("correspondences"), std::string::npos);
}

}  // namespace
}  // namespace mapstation::odometry

namespace mapstation::odometry {
namespace {

// A straight corridor along x (two walls, floor, ceiling, nothing across it): nothing in the
// scan constrains the motion along the axis.
std::vector<Eigen::Vector3d> corridorPoints(double spacing) {
  std::vector<Eigen::Vector3d> points;
  for (double x = -15.0; x <= 15.0; x += spacing) {
    for (double s = -2.0; s <= 2.0; s += spacing) {
      points.emplace_back(x, s, 0.0);   // floor
      points.emplace_back(x, s, 3.0);   // ceiling
    }
    for (double z = 0.0; z <= 3.0; z += spacing) {
      points.emplace_back(x, -2.0, z);  // walls
      points.emplace_back(x, 2.0, z);
    }
  }
  return points;
}

TEST(ScanToMapIcpDegeneracy, CorridorAxisKeepsTheGuessWhileTheRestIsCorrected) {
  VoxelHashMap map(0.5, 20);
  map.insert(corridorPoints(0.1));
  const std::vector<Eigen::Vector3d> source = corridorPoints(0.25);
  // The guess is 0.4 m off along the corridor and 0.15 m across it, 2 degrees in yaw.
  Pose3 guess = geometry::poseFromRodrigues(Eigen::Vector3d(0.4, 0.15, 0.0), Eigen::Vector3d(0.0, 0.0, 0.035));
  ScanToMapIcpOptions o;
  o.max_correspondence_distance = 0.5;
  o.kernel_scale = 0.05;
  // Point-to-point matches on this regular grid would snap the axis to the sampling pattern.
  o.max_point_to_point_distance = 0.0;
  const ScanToMapIcpResult r = alignScanToMap(source, map, guess, o);
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_GE(r.degenerate_directions, 1);
  EXPECT_LT(r.min_eigenvalue_ratio, o.degeneracy_ratio);
  // Across the corridor and in yaw the walls pull the pose back; along it nothing moves it.
  EXPECT_NEAR(r.pose.translation().y(), 0.0, 0.01);
  EXPECT_NEAR(r.pose.translation().x(), 0.4, 0.01);
  EXPECT_LT(Eigen::AngleAxisd(r.pose.linear()).angle(), 0.2 * M_PI / 180.0);

  // A room (a wall across the corridor too) is constrained everywhere.
  std::vector<Eigen::Vector3d> room = corridorPoints(0.1);
  for (double s = -2.0; s <= 2.0; s += 0.1) {
    for (double z = 0.0; z <= 3.0; z += 0.1) room.emplace_back(15.0, s, z);
  }
  VoxelHashMap room_map(0.5, 20);
  room_map.insert(room);
  std::vector<Eigen::Vector3d> room_source;
  for (std::size_t i = 0; i < room.size(); i += 6) room_source.push_back(room[i]);
  guess.translation().x() = 0.1;
  const ScanToMapIcpResult constrained = alignScanToMap(room_source, room_map, guess, o);
  ASSERT_TRUE(constrained.ok) << constrained.message;
  EXPECT_EQ(constrained.degenerate_directions, 0);
  EXPECT_GT(constrained.min_eigenvalue_ratio, o.degeneracy_ratio);
  EXPECT_NEAR(constrained.pose.translation().x(), 0.0, 0.02);
}

TEST(ScanToMapIcpDegeneracy, ConstrainedStepEqualsTheFullSolveWhenNothingIsDegenerate) {
  geometry::Matrix6d H = geometry::Matrix6d::Identity() * 10.0;
  H(0, 1) = H(1, 0) = 2.0;
  const Vector6d g = (Vector6d() << 1, -2, 3, 0.1, -0.2, 0.3).finished();
  int degenerate = -1;
  const Vector6d step = constrainedStep(H, g, 10.0, 1e-3, &degenerate);
  EXPECT_EQ(degenerate, 0);
  EXPECT_LT((step + H.ldlt().solve(g)).norm(), 1e-12);
  // A zero row: that direction is left out and the step has no component along it.
  H.row(2).setZero();
  H.col(2).setZero();
  const Vector6d partial = constrainedStep(H, g, 10.0, 1e-3, &degenerate);
  EXPECT_EQ(degenerate, 1);
  EXPECT_NEAR(partial(2), 0.0, 1e-12);
  EXPECT_TRUE(partial.allFinite());
}

}  // namespace
}  // namespace mapstation::odometry
