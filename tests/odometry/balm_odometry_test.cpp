// The odometry on real data: 30 BALM keyframes (0.5 s apart, ~80 k points each) against the
// LIO poses shipped with them. The goal is an ATE of at most 3 cm.
#include <gtest/gtest.h>

#include "balm_keyframes.hpp"
#include "test_data.hpp"

namespace mapstation::odometry {
namespace {

TEST(BalmOdometry, DefaultOptionsTrackTheLioPosesWithinThreeCentimetres) {
  MAPSTATION_SHARED_DATA_OR_SKIP(folder, "lidar/balm_realworld_30_59");
  const test::BalmKeyframes data = test::loadBalmKeyframes(folder);
  ASSERT_EQ(data.scans.size(), 30u);
  ASSERT_EQ(data.indices.front(), 30);
  const test::BalmRun run = test::runOdometryOnBalm(data, LidarOdometryOptions{});
  EXPECT_EQ(run.failures, 0);
  EXPECT_LE(run.ate_rmse_m, 0.03);
  EXPECT_LE(run.ate_se3_rmse_m, 0.03);
  EXPECT_LE(run.ate_max_m, 0.08);
  std::printf("BALM: ATE %.2f cm (se3 %.2f cm, max %.2f cm), rotation %.3f deg\n", 100 * run.ate_rmse_m,
              100 * run.ate_se3_rmse_m, 100 * run.ate_max_m, run.rotation_rmse_deg);
}

}  // namespace
}  // namespace mapstation::odometry
