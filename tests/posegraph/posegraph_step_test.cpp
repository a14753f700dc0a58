// The batch step "posegraph" (core/pipeline/src/steps/posegraph_step.cpp) on an in-memory
// session built from a synthetic loop, and the `mapstation posegraph` command line.
#include <gtest/gtest.h>

#include <fstream>
#include <stdexcept>

#include "mapstation/io/posegraph_io.hpp"
#include "mapstation/pipeline/pose_export.hpp"
#include "mapstation/posegraph/cost.hpp"
#include "mapstation/posegraph/g2o_graph.hpp"
#include "run_mapstation.hpp"
#include "steps/posegraph_step.hpp"
#include "synthetic_graphs.hpp"
#include "test_data.hpp"

namespace mapstation {
namespace {

using posegraph::test::SyntheticGraph;

// Scans with the noisy odometry as their poses, odometry edges, loop closures accepted, and one
// gross outlier loop marked rejected (which must not be used).
session::Session sessionFrom(const SyntheticGraph& s) {
  session::Session session;
  for (const auto& [id, pose] : s.odometry.poses3) {
    session::Scan scan;
    scan.id = id;
    scan.file = "scan_" + std::to_string(id) + ".pcd";
    scan.odometry = pose;
    session.scans.push_back(scan);
  }
  for (const auto& e : s.graph.edges3) {
    const geometry::Matrix6d info = pipeline::tangentInformationFromG2o(e.information);
    if (e.kind == "odometry") {
      session.edges.push_back({e.from, e.to, e.measurement, info, "odometry"});
    } else {
      session::LoopClosure loop;
      loop.id = static_cast<session::LoopId>(session.loop_closures.size());
      loop.from = e.from;
      loop.to = e.to;
      loop.measurement = e.measurement;
      loop.information = info;
      loop.status = session::LoopStatus::Accepted;
      session.loop_closures.push_back(loop);
    }
  }
  session::LoopClosure bad;
  bad.id = static_cast<session::LoopId>(session.loop_closures.size());
  bad.from = 3;
  bad.to = 70;
  bad.measurement = geometry::makePose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(30, 0, 0));
  bad.status = session::LoopStatus::Rejected;
  session.loop_closures.push_back(bad);
  return session;
}

TEST(PosegraphStep, WritesOptimizedPosesCloserToTheTruth) {
  const SyntheticGraph s = posegraph::test::makeLoopGraph(3, 3, 40, 0.03, 0.01, 0.0, 5);
  session::Session session = sessionFrom(s);
  auto step = pipeline::makePosegraphStep(nlohmann::json::object());
  pipeline::Progress progress;
  pipeline::StepResult result = step->run(session, progress);
  ASSERT_TRUE(result.command);
  result.command->apply(session);
  posegraph::Values optimized;
  for (const auto& scan : session.scans) {
    ASSERT_TRUE(scan.optimized) << "scan " << scan.id;
    optimized.poses3[scan.id] = *scan.optimized;
  }
  const double before = posegraph::test::translationRmse(s.truth, s.odometry);
  const double after = posegraph::test::translationRmse(s.truth, optimized);
  EXPECT_LT(after, 0.5 * before) << "odometry " << before << " m, optimized " << after << " m";
  EXPECT_EQ(result.summary.figures["accepted_loops"], s.graph.edges3.size() - (s.odometry.poses3.size() - 1));
  EXPECT_EQ(result.summary.figures["edges"], s.graph.edges3.size());  // the rejected loop is not an edge
  EXPECT_TRUE(result.summary.figures["converged"].get<bool>()) << result.summary.text;
  EXPECT_NE(result.summary.text.find("chi2"), std::string::npos);
}

TEST(PosegraphStep, FlagsAcceptedLoopsTheSolutionDisagreesWith) {
  const SyntheticGraph s = posegraph::test::makeLoopGraph(3, 3, 40, 0.03, 0.01, 0.0, 5);
  session::Session session = sessionFrom(s);
  // The 30 m outlier loop, accepted as if verified: the robust kernel down-weights it.
  session::LoopClosure& bad = session.loop_closures.back();
  bad.status = session::LoopStatus::Accepted;
  bad.verified = true;
  bad.reason = "consistent with 2 other loops";
  const session::LoopId bad_id = bad.id;
  pipeline::Progress progress;
  pipeline::StepResult result = pipeline::makePosegraphStep(nlohmann::json::object())->run(session, progress);
  ASSERT_TRUE(result.command);
  result.command->apply(session);
  const session::LoopClosure* flagged = session.findLoop(bad_id);
  ASSERT_NE(flagged, nullptr);
  EXPECT_EQ(flagged->status, session::LoopStatus::Accepted);  // the operator decides
  EXPECT_FALSE(flagged->verified);
  EXPECT_EQ(flagged->reason.rfind("suspect after the pose graph", 0), 0u) << flagged->reason;
  EXPECT_NE(flagged->reason.find("consistent with 2 other loops"), std::string::npos);
  EXPECT_GE(result.summary.figures["flagged_loops"].get<int>(), 1);
  EXPECT_NE(result.summary.text.find("accepted loops flagged"), std::string::npos) << result.summary.text;
  // One command: undo takes the flag back with the poses.
  result.command->revert(session);
  EXPECT_TRUE(session.findLoop(bad_id)->verified);
}

TEST(PosegraphStep, RefusesBadOptionsNamingTheKey) {
  try {
    pipeline::makePosegraphStep({{"robsut", "cauchy"}});
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("robsut"), std::string::npos) << e.what();
  }
  EXPECT_THROW(pipeline::makePosegraphStep({{"param", "euler"}}), std::invalid_argument);
  EXPECT_THROW(pipeline::makePosegraphStep({{"max_iterations", -3}}), std::invalid_argument);
  EXPECT_THROW(pipeline::makePosegraphStep({{"robust_scale", "big"}}), std::invalid_argument);
  EXPECT_NO_THROW(pipeline::makePosegraphStep({{"param", "tait-bryan"}, {"init", "poses"}, {"robust", "huber"}}));
}

TEST(PosegraphStep, SessionWithoutPosesIsAClearError) {
  session::Session session;
  session.scans.push_back(session::Scan{});
  auto step = pipeline::makePosegraphStep({});
  pipeline::Progress progress;
  EXPECT_THROW(step->run(session, progress), std::runtime_error);
}

TEST(PosegraphCli, OptimizesAFileAndWritesVerticesEdgesAndJson) {
  MAPSTATION_SHARED_DATA_OR_SKIP(input, "posegraph/smallGrid3D.g2o");
  const auto dir = test::freshTempDir("posegraph_cli");
  const test::CliRun run = test::runMapstation({"posegraph", input.string(), "-o", (dir / "out.g2o").string(),
                                                "--param", "rodrigues", "--init", "chordal", "--robust", "none",
                                                "--threads", "1", "--json", (dir / "summary.json").string()});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("termination"), std::string::npos) << run.out;
  const io::PoseGraphFile out = io::readPoseGraph(dir / "out.g2o");
  const io::PoseGraphFile in = io::readPoseGraph(input);
  EXPECT_EQ(out.vertices3.size(), in.vertices3.size());
  EXPECT_EQ(out.edges3.size(), in.edges3.size());
  const auto graph = posegraph::graphFromFile(out);
  EXPECT_LE(posegraph::g2oChi2(graph.graph, graph.values), 458.153786 * (1 + 1e-4));
  const nlohmann::json summary = nlohmann::json::parse(test::readFileText(dir / "summary.json"));
  EXPECT_EQ(summary["parameterization"], "rodrigues");
  EXPECT_EQ(summary["threads_used"], 1);
  EXPECT_FALSE(summary["iteration_log"].empty());
}

TEST(PosegraphCli, BadInputsExitWithAClearMessage) {
  const auto dir = test::freshTempDir("posegraph_cli_bad");
  const test::CliRun usage = test::runMapstation({"posegraph", "x.g2o", "-o", (dir / "o.g2o").string(), "--param", "euler"});
  EXPECT_EQ(usage.exit_code, 2);
  EXPECT_NE(usage.err.find("--param"), std::string::npos) << usage.err;
  const test::CliRun missing = test::runMapstation({"posegraph", (dir / "none.g2o").string(), "-o", (dir / "o.g2o").string()});
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_NE(missing.err.find("none.g2o"), std::string::npos) << missing.err;
  // Edges only and --init file: the first vertex without a VERTEX line is named.
  {
    std::ofstream f(dir / "edges.g2o");
    f << "EDGE_SE2 0 1 1 0 0 1 0 0 1 0 1\n";
  }
  const test::CliRun no_vertices =
      test::runMapstation({"posegraph", (dir / "edges.g2o").string(), "-o", (dir / "o.g2o").string(), "--init", "file"});
  EXPECT_EQ(no_vertices.exit_code, 1);
  EXPECT_NE(no_vertices.err.find("vertex 0 has no initial pose"), std::string::npos) << no_vertices.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "o.g2o"));
}

}  // namespace
}  // namespace mapstation
