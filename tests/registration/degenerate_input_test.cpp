// Degenerate input gets a clear failure status and the initial guess back, never a garbage pose.
#include <gtest/gtest.h>

#include <random>

#include "garage_scan.hpp"
#include "mapstation/registration/register_clouds.hpp"

namespace reg = mapstation::registration;
namespace mt = mapstation::test;
using mapstation::geometry::Pose3;

namespace {

const reg::RegistrationMethod kMethods[] = {reg::RegistrationMethod::Icp, reg::RegistrationMethod::PlaneIcp,
                                            reg::RegistrationMethod::Ndt};

reg::RegistrationOptions optionsFor(reg::RegistrationMethod m) {
  reg::RegistrationOptions o;
  o.method = m;
  o.voxel_size = 0.1;
  return o;
}

std::vector<Eigen::Vector3d> plane(double noise, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, noise);
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < 100; ++i) {
    for (int j = 0; j < 100; ++j) points.emplace_back(0.1 * i - 5, 0.1 * j - 5, noise > 0 ? n(rng) : 0.0);
  }
  return points;
}

void expectFailure(const reg::RegistrationResult& r, reg::RegistrationStatus status, const Pose3& guess) {
  EXPECT_EQ(r.status, status) << r.summary();
  EXPECT_FALSE(r.usable());
  EXPECT_FALSE(r.message.empty());
  EXPECT_EQ(r.run().status, mapstation::common::RunStatus::Failed);
  EXPECT_EQ(r.run().message, r.message);
  EXPECT_TRUE(r.T_target_source.isApprox(guess, 0.0)) << "the guess must come back unchanged";
}

}  // namespace

TEST(RegistrationDegenerate, EmptyCloudsFail) {
  const auto scan = mt::garageScan(mt::garageSensorPose(10.0), 0.0, 1, 8);
  const Pose3 guess = mt::randomPose(5, 0.3, 1);
  for (auto m : kMethods) {
    const auto r1 = reg::registerClouds({}, scan, guess, optionsFor(m));
    expectFailure(r1, reg::RegistrationStatus::EmptyInput, guess);
    EXPECT_NE(r1.message.find("source"), std::string::npos);
    expectFailure(reg::registerClouds(scan, {}, guess, optionsFor(m)), reg::RegistrationStatus::EmptyInput, guess);
  }
}

TEST(RegistrationDegenerate, FewerThanTenPointsFail) {
  const auto scan = mt::garageScan(mt::garageSensorPose(10.0), 0.0, 1, 8);
  const std::vector<Eigen::Vector3d> few(scan.begin(), scan.begin() + 9);
  for (auto m : kMethods) {
    const auto r = reg::registerClouds(few, scan, Pose3::Identity(), optionsFor(m));
    expectFailure(r, reg::RegistrationStatus::TooFewPoints, Pose3::Identity());
    EXPECT_NE(r.message.find("only 9 points"), std::string::npos) << r.message;
  }
}

TEST(RegistrationDegenerate, ASinglePlaneFails) {
  const Pose3 guess = mt::randomPose(2, 0.2, 4);
  for (double noise : {0.0, 0.005}) {
    const auto source = plane(noise, 1), target = plane(noise, 2);
    for (auto m : kMethods) {
      const auto r = reg::registerClouds(source, target, guess, optionsFor(m));
      expectFailure(r, reg::RegistrationStatus::Degenerate, guess);
      EXPECT_NE(r.message.find("plane"), std::string::npos) << r.message;
    }
  }
}

TEST(RegistrationDegenerate, CloudsThatDoNotOverlapFail) {
  const auto scan = mt::garageScan(mt::garageSensorPose(10.0), 0.0, 1, 4);
  Pose3 far = Pose3::Identity();
  far.translation() = Eigen::Vector3d(500, 0, 0);
  for (auto m : kMethods) {
    expectFailure(reg::registerClouds(scan, scan, far, optionsFor(m)), reg::RegistrationStatus::TooFewCorrespondences,
                  far);
  }
}

TEST(RegistrationDegenerate, InvalidOptionsNameTheField) {
  const auto scan = mt::garageScan(mt::garageSensorPose(10.0), 0.0, 1, 8);
  reg::RegistrationOptions o;
  o.voxel_size = -1;
  auto r = reg::registerClouds(scan, scan, Pose3::Identity(), o);
  EXPECT_EQ(r.status, reg::RegistrationStatus::InvalidOptions);
  EXPECT_NE(r.message.find("voxel_size"), std::string::npos);
  o = {};
  o.icp.correspondence_distances.clear();
  r = reg::registerClouds(scan, scan, Pose3::Identity(), o);
  EXPECT_NE(r.message.find("icp.correspondence_distances"), std::string::npos);
  o = {};
  o.method = reg::RegistrationMethod::Ndt;
  o.ndt.neighbour_cells = 3;
  r = reg::registerClouds(scan, scan, Pose3::Identity(), o);
  EXPECT_NE(r.message.find("ndt.neighbour_cells"), std::string::npos);
}
