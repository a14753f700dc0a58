// `mapstation --batch` and `mapstation export` run as the built binary on a tiny session.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "mapstation/io/point_cloud_io.hpp"
#include "mapstation/io/posegraph_io.hpp"
#include "mapstation/io/trajectory_io.hpp"
#include "mapstation/session/session.hpp"
#include "run_mapstation.hpp"
#include "test_data.hpp"
#include "tiny_session.hpp"

namespace mapstation {
namespace {

namespace fs = std::filesystem;

using test::CliRun;
using test::readFileText;
using test::runMapstation;

struct CliTest : ::testing::Test {
  void SetUp() override {
    scratch = test::freshTempDir("cli_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    session_dir = scratch / "session";
    test::writeTinySession(session_dir, 3);
  }
  fs::path scratch, session_dir;
};

TEST_F(CliTest, BatchWithAFailingStepExits1WithTheMessageAndKeepsTheSession) {
  // The tiny session has no grid map, so the plan step cannot run.
  const std::string before = readFileText(session_dir / session::kSessionFileName);
  const CliRun run = runMapstation({"--batch", session_dir.string(), "--steps", "plan", "--json",
                                     (scratch / "report.json").string()},
                                    scratch);
  EXPECT_EQ(run.exit_code, 1) << run.err;
  EXPECT_NE(run.err.find("the session has no grid map"), std::string::npos) << run.err;
  EXPECT_NE(run.out.find("plan"), std::string::npos) << run.out;  // the summary table
  EXPECT_NE(run.out.find("failed"), std::string::npos) << run.out;
  EXPECT_EQ(readFileText(session_dir / session::kSessionFileName), before);

  const nlohmann::json report = nlohmann::json::parse(readFileText(scratch / "report.json"));
  EXPECT_EQ(report["ok"], false);
  ASSERT_EQ(report["steps"].size(), 1u);
  EXPECT_EQ(report["steps"][0]["name"], "plan");
  EXPECT_EQ(report["steps"][0]["status"], "failed");
  EXPECT_NE(report["steps"][0]["message"].get<std::string>().find("no grid map"), std::string::npos);
  EXPECT_TRUE(report["steps"][0]["figures"].is_object());
  EXPECT_TRUE(report["steps"][0]["seconds"].is_number());
}

TEST_F(CliTest, BatchBadUsageExits2) {
  const CliRun unknown = runMapstation({"--batch", session_dir.string(), "--steps", "odometry,bogus"}, scratch);
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_NE(unknown.err.find("unknown step 'bogus'; valid steps: odometry, loops, posegraph, refine, flatten, plan"),
            std::string::npos)
      << unknown.err;
  EXPECT_NE(unknown.err.find("usage: mapstation --batch"), std::string::npos);

  // Each run costs a process start (about 0.2 s here), so only a few more of the usage errors.
  EXPECT_EQ(runMapstation({"--batch", session_dir.string(), "--frobnicate"}, scratch).exit_code, 2);
}

TEST_F(CliTest, BatchRefusesABadConfig) {
  std::ofstream(scratch / "bad.json") << "{\"odometri\": {}}";
  const CliRun typo =
      runMapstation({"--batch", session_dir.string(), "--config", (scratch / "bad.json").string()}, scratch);
  EXPECT_EQ(typo.exit_code, 1);
  EXPECT_NE(typo.err.find("unknown step 'odometri'"), std::string::npos) << typo.err;

  std::ofstream(scratch / "broken.json") << "{\"odometry\": ";
  const CliRun broken =
      runMapstation({"--batch", session_dir.string(), "--config", (scratch / "broken.json").string()}, scratch);
  EXPECT_EQ(broken.exit_code, 1);
  EXPECT_NE(broken.err.find("not valid JSON"), std::string::npos) << broken.err;
}

TEST_F(CliTest, ExportPosesAndMap) {
  const CliRun tum = runMapstation({"export", session_dir.string(), "--poses", "initial", "--format", "tum", "-o",
                                     (scratch / "initial.tum").string()},
                                    scratch);
  ASSERT_EQ(tum.exit_code, 0) << tum.err;
  const geometry::Trajectory poses = io::readTrajectory(scratch / "initial.tum", io::TrajectoryFormat::Tum);
  ASSERT_EQ(poses.size(), 3u);
  EXPECT_DOUBLE_EQ(poses[2].t, 12.0);
  EXPECT_TRUE(poses[2].pose.isApprox(test::tinyInitialPose(2), 1e-9));

  const CliRun map = runMapstation(
      {"export", session_dir.string(), "--map", (scratch / "map.pcd").string(), "--voxel", "1"}, scratch);
  ASSERT_EQ(map.exit_code, 0) << map.err;
  EXPECT_EQ(io::readPointCloud(scratch / "map.pcd").size(), 6u);  // 2 clusters x 3 scans, 1 m apart
  EXPECT_NE(map.out.find("6 points from 3 scans"), std::string::npos) << map.out;

  const CliRun g2o = runMapstation({"export", session_dir.string(), "--poses", "initial", "--format", "g2o", "-o",
                                     (scratch / "graph.g2o").string()},
                                    scratch);
  ASSERT_EQ(g2o.exit_code, 0) << g2o.err;
  const io::PoseGraphFile graph = io::readPoseGraph(scratch / "graph.g2o");
  EXPECT_EQ(graph.vertices3.size(), 3u);
  ASSERT_EQ(graph.edges3.size(), 2u);
  EXPECT_EQ(graph.edges3[1].from, 1);
  EXPECT_EQ(graph.edges3[1].to, 2);
}

TEST_F(CliTest, ExportOfWhatTheSessionLacksExits1) {
  const CliRun odometry = runMapstation({"export", session_dir.string(), "--poses", "odometry", "--format", "kitti",
                                          "-o", (scratch / "odo.txt").string()},
                                         scratch);
  EXPECT_EQ(odometry.exit_code, 1);
  EXPECT_NE(odometry.err.find("no scan has odometry poses yet (run the odometry step)"), std::string::npos)
      << odometry.err;
  EXPECT_FALSE(fs::exists(scratch / "odo.txt"));

  const CliRun grid =
      runMapstation({"export", session_dir.string(), "--grid", "-o", (scratch / "g.yaml").string()}, scratch);
  EXPECT_EQ(grid.exit_code, 1);
  EXPECT_NE(grid.err.find("the session has no grid map yet (run the flatten step)"), std::string::npos) << grid.err;

  const CliRun plan = runMapstation({"export", session_dir.string(), "--plan", (scratch / "p.csv").string()}, scratch);
  EXPECT_EQ(plan.exit_code, 1);
  EXPECT_NE(plan.err.find("the session has no plan yet (run the plan step)"), std::string::npos) << plan.err;
}

TEST_F(CliTest, ExportBadUsageExits2) {
  const std::string s = session_dir.string();
  const std::string out = (scratch / "x.txt").string();
  EXPECT_EQ(runMapstation({"export", s, "--poses", "initial", "-o", out}, scratch).exit_code, 2);  // no --format
  EXPECT_EQ(runMapstation({"export", s, "--poses", "initially", "--format", "tum", "-o", out}, scratch).exit_code, 2);
  EXPECT_EQ(runMapstation({"export", s, "--map", "--grid", "-o", out}, scratch).exit_code, 2);
  const CliRun missing_output = runMapstation({"export", s, "--map"}, scratch);
  EXPECT_EQ(missing_output.exit_code, 2);
  EXPECT_NE(missing_output.err.find("usage: mapstation export"), std::string::npos) << missing_output.err;
}

}  // namespace
}  // namespace mapstation
