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
  EXPECT_DOUBLE_EQ(gemanMcClureWeight(0.0, 0.1), 1.0);
  EXPECT_DOUBLE_EQ(gemanMcClureWeight(0.01, 0.1), 0.25);
  EXPECT_LT(gemanMcClureWeight(1.0, 0.1), 1e-4);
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
