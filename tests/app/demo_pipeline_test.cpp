// The demo's main job end to end, as scripts/demo runs it, on a short simulated garage drive:
// simulate -> --batch odometry -> export -> eval against the simulator's ground truth, then the
// loop proposal and the pose graph.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "mapstation/session/session.hpp"
#include "run_mapstation.hpp"
#include "test_data.hpp"

namespace mapstation {
namespace {

using test::runMapstation;

TEST(DemoPipeline, SimulatedGarageOdometryScoresWithinBounds) {
  const auto dir = test::freshTempDir("demo_pipeline");
  const auto session_dir = dir / "garage";
  // 12 s: 2 s standing still, then 10 m of walking with the first turns of the figure eight.
  const auto sim = runMapstation({"simulate", "--out", session_dir.string(), "--scenario", "garage", "--sensor", "avia",
                                  "--duration", "12", "--seed", "3"});
  ASSERT_EQ(sim.exit_code, 0) << sim.err;

  const auto batch = runMapstation({"--batch", session_dir.string(), "--steps", "odometry", "--json",
                                    (dir / "report.json").string()});
  ASSERT_EQ(batch.exit_code, 0) << batch.err;
  const auto report = nlohmann::json::parse(test::readFileText(dir / "report.json"));
  EXPECT_EQ(report["steps"][0]["status"], "ok");

  const auto saved = session::loadSession(session_dir);
  ASSERT_EQ(saved.scans.size(), 120u);
  for (const auto& scan : saved.scans) EXPECT_TRUE(scan.odometry.has_value()) << scan.id;
  EXPECT_EQ(saved.edges.size(), 119u);

  const auto exported = runMapstation({"export", session_dir.string(), "--poses", "odometry", "--format", "tum", "-o",
                                       (dir / "odometry.tum").string()});
  ASSERT_EQ(exported.exit_code, 0) << exported.err;
  const auto eval = runMapstation({"eval", "--gt", (session_dir / "ground_truth" / "scan_poses.tum").string(), "--est",
                                   (dir / "odometry.tum").string(), "--json", (dir / "eval.json").string()});
  ASSERT_EQ(eval.exit_code, 0) << eval.err;
  const auto scores = nlohmann::json::parse(test::readFileText(dir / "eval.json"));
  // The odometry (LiDAR-inertial: the simulated session has an IMU) indoors, started in its own
  // frame as users run it: 0.32 cm on this session (seed 3), 0.31-0.35 cm on seeds 1-5; the bound
  // leaves a threefold margin (it was 5 cm).
  EXPECT_LT(scores["ate_rmse_m"].get<double>(), 0.01) << scores.dump(2);

  // Loop proposal and the pose graph run on the odometry result and write the optimized poses.
  const auto optimized = runMapstation({"--batch", session_dir.string(), "--steps", "loops,posegraph"});
  ASSERT_EQ(optimized.exit_code, 0) << optimized.err;
  const auto after = session::loadSession(session_dir);
  for (const auto& scan : after.scans) EXPECT_TRUE(scan.optimized.has_value()) << scan.id;
}

}  // namespace
}  // namespace mapstation
