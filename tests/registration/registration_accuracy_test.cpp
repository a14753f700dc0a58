// Known transforms on a simulated garage scan: random rotations up to 30 deg and translations up
// to 2 m, registered from identity. Without noise the source is the target's own points moved by
// the inverse transform, so the answer is exact; with noise the two clouds are independent scans.
#include <gtest/gtest.h>

#include <random>

#include "garage_scan.hpp"
#include "mapstation/registration/register_clouds.hpp"

namespace reg = mapstation::registration;
namespace mt = mapstation::test;
using mapstation::geometry::Pose3;

namespace {

// A schedule wide enough for 30 deg / 2 m in a 40 m x 30 m garage.
reg::RegistrationOptions wideOptions(reg::RegistrationMethod method, double voxel) {
  reg::RegistrationOptions o;
  o.method = method;
  o.voxel_size = voxel;
  o.icp.correspondence_distances = {4.0, 2.0, 1.0, 0.5, 0.25};
  o.icp.max_iterations = 150;
  o.ndt.resolutions = {4.0, 2.0, 1.0, 0.5};
  o.ndt.inlier_distance = 0.25;
  return o;
}

struct Case {
  double degrees, metres;
  std::uint64_t seed;
};
const Case kCases[] = {{30.0, 2.0, 1}, {20.0, 1.0, 2}, {10.0, 2.0, 3}, {30.0, 0.5, 4}};

const std::vector<Eigen::Vector3d>& target() {
  static const auto t = mt::garageScan(mt::garageSensorPose(20.0), 0.0, 1, 2);
  return t;
}

void expectRecovered(reg::RegistrationMethod method, double max_m, double max_deg) {
  reg::RegistrationOptions options = wideOptions(method, 0.0);
  // Without outliers no kernel is needed; NDT's optimum is then exactly the truth (each cell's
  // points pull symmetrically about its mean), while a kernel weighs them unevenly (~1 mm off).
  options.ndt.kernel.type = reg::RobustKernelType::None;
  for (const Case& c : kCases) {
    const Pose3 truth = mt::randomPose(c.degrees, c.metres, c.seed);
    // Every third target point, moved into the source frame: an exact correspondence exists.
    std::vector<Eigen::Vector3d> subset;
    for (std::size_t i = 0; i < target().size(); i += method == reg::RegistrationMethod::Ndt ? 1 : 3) {
      subset.push_back(target()[i]);
    }
    const auto source = mt::transformed(truth.inverse(), subset);
    const reg::RegistrationResult r = reg::registerClouds(source, target(), Pose3::Identity(), options);
    ASSERT_TRUE(r.usable()) << r.summary();
    // The shared vocabulary says the same: usable, iterations run within the budget given.
    const mapstation::common::RunSummary run = r.run();
    EXPECT_TRUE(run.usable()) << run.brief();
    EXPECT_EQ(run.converged(), r.converged());
    EXPECT_EQ(run.iterations_used, r.iterations);
    EXPECT_GT(run.iterations_given, 0);
    EXPECT_LE(run.iterations_used, run.iterations_given);
    EXPECT_NEAR(run.seconds, (r.preprocessing_ms + r.registration_ms) / 1000.0, 1e-12);
    EXPECT_LT(mt::translationError(r.T_target_source, truth), max_m) << c.degrees << " deg " << c.metres << " m: " << r.summary();
    EXPECT_LT(mt::rotationErrorDeg(r.T_target_source, truth), max_deg) << c.degrees << " deg " << c.metres << " m: " << r.summary();
    EXPECT_GT(r.fitness, 0.95);
    EXPECT_TRUE((r.information - r.information.transpose()).cwiseAbs().maxCoeff() <= 1e-6 * r.information.norm());
  }
}

}  // namespace

TEST(RegistrationAccuracy, PointToPointRecoversKnownTransformsExactly) {
  expectRecovered(reg::RegistrationMethod::Icp, 1e-3, 0.01);
}

TEST(RegistrationAccuracy, PointToPlaneRecoversKnownTransformsExactly) {
  expectRecovered(reg::RegistrationMethod::PlaneIcp, 1e-3, 0.01);
}

TEST(RegistrationAccuracy, NdtRecoversKnownTransformsExactly) {
  expectRecovered(reg::RegistrationMethod::Ndt, 1e-3, 0.01);
}

// Two independent noisy scans (2 cm range noise) of the same place: within the noise level.
TEST(RegistrationAccuracy, EveryMethodReachesTheNoiseLevelOnNoisyScans) {
  const Pose3 sensor = mt::garageSensorPose(20.0);
  const auto noisy_target = mt::garageScan(sensor, 0.02, 11);
  const Pose3 truth = mt::randomPose(15.0, 1.0, 5);
  const auto source = mt::transformed(truth.inverse(), mt::garageScan(sensor, 0.02, 12));
  for (auto method : {reg::RegistrationMethod::Icp, reg::RegistrationMethod::PlaneIcp, reg::RegistrationMethod::Ndt}) {
    const reg::RegistrationResult r = reg::registerClouds(source, noisy_target, Pose3::Identity(), wideOptions(method, 0.1));
    ASSERT_TRUE(r.usable()) << r.summary();
    EXPECT_LT(mt::translationError(r.T_target_source, truth), 0.01) << r.summary();
    EXPECT_LT(mt::rotationErrorDeg(r.T_target_source, truth), 0.1) << r.summary();
    EXPECT_GT(r.inlier_rmse, 0.0);
    EXPECT_LT(r.inlier_rmse, 0.1);
  }
}

// 30 % of the source replaced by points scattered through the garage: a robust kernel keeps them
// from pulling the solution.
TEST(RegistrationAccuracy, ThirtyPercentOutliersAreToleratedWithARobustKernel) {
  const Pose3 truth = mt::randomPose(10.0, 1.0, 9);
  std::vector<Eigen::Vector3d> source;
  for (std::size_t i = 0; i < target().size(); i += 3) source.push_back(target()[i]);
  source = mt::transformed(truth.inverse(), source);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> ux(-20, 20), uy(-15, 15), uz(-2, 3);
  const std::size_t outliers = source.size() * 3 / 7;  // 30 % of the final cloud
  for (std::size_t i = 0; i < outliers; ++i) source.emplace_back(ux(rng), uy(rng), uz(rng));
  for (auto method : {reg::RegistrationMethod::Icp, reg::RegistrationMethod::PlaneIcp, reg::RegistrationMethod::Ndt}) {
    reg::RegistrationOptions o = wideOptions(method, 0.0);
    o.icp.kernel = {reg::RobustKernelType::Cauchy, 0.05};
    const reg::RegistrationResult r = reg::registerClouds(source, target(), Pose3::Identity(), o);
    ASSERT_TRUE(r.usable()) << r.summary();
    EXPECT_LT(mt::translationError(r.T_target_source, truth), 0.005) << r.summary();
    EXPECT_LT(mt::rotationErrorDeg(r.T_target_source, truth), 0.05) << r.summary();
    EXPECT_LT(r.fitness, 0.85);  // the outliers are not inliers
  }
}
