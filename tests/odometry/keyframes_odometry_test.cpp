// The LiDAR-only odometry step on real sparse solid-state keyframes, as a user runs it: a session
// made from the scans and their times (as `mapstation new --scans --timestamps` does), the
// odometry step with its default options (nothing chosen for the data set), then the odometry
// poses against the sequence's loop-corrected reference. hku_mb_keyframes: 457 Livox keyframes,
// ~70 degree field of view, 3.4-5.3 k points, 0.5 s apart with gaps up to 13.5 s, 95 m of path.
// The goal is an ATE of at most 0.15 m.
#include <gtest/gtest.h>

#include "keyframe_sequence.hpp"
#include "mapstation/session/new_session.hpp"
#include "steps/odometry_step.hpp"
#include "test_data.hpp"

namespace mapstation::odometry {
namespace {

TEST(KeyframesOdometry, StepWithDefaultOptionsTracksTheHkuMainBuildingKeyframes) {
  MAPSTATION_SHARED_DATA_OR_SKIP(folder, "lidar/hku_mb_keyframes");
  session::NewSessionOptions o;
  o.session_dir = test::freshTempDir("keyframes_odometry_hku");
  o.scans = (folder / "Scans").string();
  o.timestamps = folder / "times.txt";
  const session::NewSessionResult created = session::createNewSession(o);
  ASSERT_EQ(created.session.scans.size(), 457u);

  pipeline::Progress progress;
  const pipeline::StepResult result = pipeline::makeOdometryStep(nlohmann::json::object())->run(created.session, progress);
  session::Session s = created.session;
  ASSERT_TRUE(result.command);
  result.command->apply(s);
  EXPECT_EQ(result.summary.figures.at("failures").get<int>(), 0) << result.summary.text;
  EXPECT_EQ(result.summary.figures.at("edges").get<int>(), 456);
  // Chosen from the data: keyframes thinned to ~0.5 m need a map voxel well above the 0.2-0.3 m of
  // dense sweeps (3 x the spacing, or the reach of a 1 s prediction at 2 m/s).
  EXPECT_GE(result.summary.figures.at("map_voxel_size").get<double>(), 1.4);
  EXPECT_LE(result.summary.figures.at("map_voxel_size").get<double>(), 2.0);
  EXPECT_EQ(result.summary.figures.at("scan_fitness").size(), 457u);

  const test::KeyframeSequence reference = test::loadKeyframeSequence(folder, "optimized_poses.txt");
  test::KeyframeRun run;
  for (std::size_t i = 0; i < s.scans.size(); ++i) {
    ASSERT_TRUE(s.scans[i].odometry.has_value());
    run.estimate.push_back({reference.times[i], *s.scans[i].odometry});
  }
  test::scoreKeyframeRun(reference, run);
  std::printf("hku_mb_keyframes, odometry step: ATE %.3f m (max %.3f m), rotation %.2f deg, %d steps off by > 0.2 m / 3 deg\n%s\n",
              run.ate_se3_rmse_m, run.ate_se3_max_m, run.rotation_rmse_deg, run.bad_steps, result.summary.text.c_str());
  EXPECT_LE(run.ate_se3_rmse_m, 0.15);
  EXPECT_LE(run.bad_steps, 5);
}

}  // namespace
}  // namespace mapstation::odometry
