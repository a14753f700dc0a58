// 1 and 2 threads give the same pose, fitness and information: the reductions run over fixed
// chunks in a fixed order, so the results are identical, not only close.
#include <gtest/gtest.h>

#include "garage_scan.hpp"
#include "mapstation/registration/register_clouds.hpp"

namespace reg = mapstation::registration;
namespace mt = mapstation::test;
using mapstation::geometry::Pose3;

TEST(RegistrationThreads, OneAndTwoThreadsGiveIdenticalResults) {
  const Pose3 sensor = mt::garageSensorPose(30.0);
  const auto target = mt::garageScan(sensor, 0.02, 1);
  const Pose3 truth = mt::randomPose(8.0, 0.7, 2);
  const auto source = mt::transformed(truth.inverse(), mt::garageScan(sensor, 0.02, 2));
  for (auto m : {reg::RegistrationMethod::Icp, reg::RegistrationMethod::PlaneIcp, reg::RegistrationMethod::Ndt}) {
    reg::RegistrationOptions o;
    o.method = m;
    o.voxel_size = 0.1;
    o.threads = 1;
    const auto one = reg::registerClouds(source, target, Pose3::Identity(), o);
    o.threads = 2;
    const auto two = reg::registerClouds(source, target, Pose3::Identity(), o);
    ASSERT_TRUE(one.usable()) << one.summary();
    EXPECT_EQ(one.threads_used, 1);
    EXPECT_EQ(two.threads_used, 2);
    EXPECT_EQ(one.iterations, two.iterations);
    EXPECT_EQ(one.inliers, two.inliers);
    EXPECT_LE((one.T_target_source.matrix() - two.T_target_source.matrix()).cwiseAbs().maxCoeff(), 1e-12) << one.method;
    EXPECT_LE((one.information - two.information).cwiseAbs().maxCoeff(), 1e-9 * one.information.cwiseAbs().maxCoeff());
    EXPECT_DOUBLE_EQ(one.fitness, two.fitness);
    EXPECT_DOUBLE_EQ(one.inlier_rmse, two.inlier_rmse);
  }
}
