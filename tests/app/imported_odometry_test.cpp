// An odometry from another tool through the back end, as a user runs it: a simulated drive with
// a drifted odometry (`simulate --drifted-odometry`), imported with `new --odometry`, then
// `--batch --steps loops,posegraph,refine` without the odometry step.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "mapstation/io/trajectory_io.hpp"
#include "mapstation/session/session.hpp"
#include "run_mapstation.hpp"
#include "test_data.hpp"

namespace mapstation {
namespace {

namespace fs = std::filesystem;
using test::runMapstation;

TEST(ImportedOdometry, DriftedSimulationThroughLoopsPosegraphAndRefine) {
  const auto dir = test::freshTempDir("imported_odometry");
  const auto sim_dir = dir / "sim";
  // 12 s: 2 s standing still, then 10 m of walking.
  const auto sim = runMapstation({"simulate", "--out", sim_dir.string(), "--duration", "12", "--seed", "5",
                                  "--drifted-odometry", "--drift-scale", "2"});
  ASSERT_EQ(sim.exit_code, 0) << sim.err;
  const fs::path drifted = sim_dir / "ground_truth" / "drifted_odometry.tum";
  EXPECT_NE(sim.out.find("drifted odometry: " + drifted.string()), std::string::npos) << sim.out;
  const geometry::Trajectory odometry = io::readTrajectory(drifted, io::TrajectoryFormat::Tum);
  const geometry::Trajectory truth =
      io::readTrajectory(sim_dir / "ground_truth" / "scan_poses.tum", io::TrajectoryFormat::Tum);
  ASSERT_EQ(odometry.size(), 120u);
  ASSERT_EQ(truth.size(), 120u);
  EXPECT_EQ(odometry.back().t, truth.back().t);
  EXPECT_GT((odometry.back().pose.translation() - truth.back().pose.translation()).norm(), 0.005);

  // A session of the simulated scans whose only poses are the imported odometry.
  const auto session_dir = dir / "imported";
  const auto created = runMapstation({"new", session_dir.string(), "--scans", (sim_dir / "scans" / "*.pcd").string(),
                                      "--odometry", drifted.string()});
  ASSERT_EQ(created.exit_code, 0) << created.err;
  EXPECT_NE(created.out.find("odometry: 120 of 120 in the file, in order (tum); 119 odometry edges"), std::string::npos)
      << created.out;
  const session::Session imported = session::loadSession(session_dir);
  ASSERT_EQ(imported.edges.size(), 119u);
  EXPECT_TRUE(imported.scans[7].odometry->isApprox(odometry[7].pose, 1e-9));

  const auto batch = runMapstation({"--batch", session_dir.string(), "--steps", "loops,posegraph,refine", "--json",
                                    (dir / "report.json").string()});
  ASSERT_EQ(batch.exit_code, 0) << batch.out << batch.err;
  EXPECT_EQ(batch.err.find("no pose-graph edges"), std::string::npos) << batch.err;
  const auto report = nlohmann::json::parse(test::readFileText(dir / "report.json"));
  ASSERT_EQ(report["steps"].size(), 3u);
  for (const auto& step : report["steps"]) EXPECT_EQ(step["status"], "ok") << step.dump(2);
  EXPECT_GE(report["steps"][1]["figures"]["edges"].get<int>(), 119) << report["steps"][1].dump(2);
  const session::Session after = session::loadSession(session_dir);
  for (const auto& scan : after.scans) {
    EXPECT_TRUE(scan.optimized.has_value()) << scan.id;
    EXPECT_TRUE(scan.refined.has_value()) << scan.id;
  }
}

}  // namespace
}  // namespace mapstation
