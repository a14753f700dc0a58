// The optimizer on tiny graphs with known answers, synthetic loops (with planted outliers),
// non-positive-definite information, gauge handling, the callback, and bad inputs.
#include <gtest/gtest.h>

#include <algorithm>
#include <stdexcept>

#include "mapstation/geometry/rotation.hpp"
#include "mapstation/posegraph/cost.hpp"
#include "mapstation/posegraph/initialization.hpp"
#include "mapstation/posegraph/optimizer.hpp"
#include "synthetic_graphs.hpp"

namespace mapstation::posegraph {
namespace {

Pose3 pose(double x, double y, double z, double yaw) {
  return geometry::makePose(geometry::rotationFromRodrigues(Eigen::Vector3d(0, 0, yaw)), Eigen::Vector3d(x, y, z));
}

// A square of four poses whose edges are consistent: the optimum has chi2 = 0 and the poses
// are the true ones, from any reasonable start.
Graph squareGraph(int dimension) {
  Graph g;
  g.dimension = dimension;
  const Pose3 truth[4] = {pose(0, 0, 0, 0), pose(2, 0, 0, M_PI / 2), pose(2, 2, 0, M_PI), pose(0, 2, 0, -M_PI / 2)};
  for (int k = 0; k < 4; ++k) {
    const int j = (k + 1) % 4;
    if (dimension == 3) {
      g.addEdge(Edge3{k, j, geometry::relativePose(truth[k], truth[j]), Matrix6d::Identity(), std::nullopt, ""});
    } else {
      g.addEdge(Edge2{k, j, geometry::relativePose(Pose2::fromPose3(truth[k]), Pose2::fromPose3(truth[j])),
                      Eigen::Matrix3d::Identity(), std::nullopt, ""});
    }
  }
  return g;
}

Values perturbedSquare(int dimension) {
  Values v;
  const Pose3 start[4] = {pose(0, 0, 0, 0), pose(2.3, 0.2, 0.1, 1.3), pose(1.8, 2.4, -0.2, 3.3), pose(-0.2, 1.7, 0.1, -1.3)};
  for (int k = 0; k < 4; ++k) {
    if (dimension == 3) v.poses3[k] = start[k];
    else v.poses2[k] = Pose2::fromPose3(start[k]);
  }
  return v;
}

class SquareTest : public ::testing::TestWithParam<std::tuple<int, Parameterization, LinearSolverType>> {};

TEST_P(SquareTest, ReachesTheExactSolution) {
  const auto [dimension, param, solver] = GetParam();
  OptimizerOptions options;
  options.parameterization = param;
  options.linear_solver = solver;
  const Graph g = squareGraph(dimension);
  const OptimizationResult r = optimize(g, perturbedSquare(dimension), options);
  EXPECT_TRUE(r.summary.converged()) << r.summary.fullReport();
  EXPECT_LT(r.summary.final_chi2, 1e-12) << r.summary.fullReport();
  EXPECT_GT(r.summary.initial_chi2, 0.1);
  EXPECT_EQ(r.summary.anchored_components, 1u);  // no fixed vertex: the first one was fixed
  EXPECT_EQ(r.summary.free_vertices, 3u);
  EXPECT_EQ(r.summary.linear_solver_used, solver);
  EXPECT_NEAR(g2oChi2(g, r.values), r.summary.final_chi2, 1e-12);
  // Vertex 0 stayed where it was (the gauge); vertex 2 is at (2, 2) facing pi.
  if (dimension == 3) {
    EXPECT_TRUE(r.values.poses3.at(0).isApprox(pose(0, 0, 0, 0)));
    EXPECT_NEAR((r.values.poses3.at(2).translation() - Eigen::Vector3d(2, 2, 0)).norm(), 0.0, 1e-6);
  } else {
    EXPECT_NEAR(r.values.poses2.at(2).x, 2.0, 1e-6);
    EXPECT_NEAR(r.values.poses2.at(2).y, 2.0, 1e-6);
    EXPECT_NEAR(std::abs(r.values.poses2.at(2).theta), M_PI, 1e-6);
  }
  // Every iteration is logged with a cost that never goes up.
  ASSERT_EQ(static_cast<int>(r.summary.iteration_log.size()), r.summary.iterations);
  for (std::size_t k = 1; k < r.summary.iteration_log.size(); ++k) {
    EXPECT_LE(r.summary.iteration_log[k].cost, r.summary.iteration_log[k - 1].cost);
  }
}

INSTANTIATE_TEST_SUITE_P(
    DimensionsParameterizationsSolvers, SquareTest,
    ::testing::Values(std::make_tuple(3, Parameterization::TaitBryan, LinearSolverType::Cholmod),
                      std::make_tuple(3, Parameterization::Quaternion, LinearSolverType::Cholmod),
                      std::make_tuple(3, Parameterization::Rodrigues, LinearSolverType::Cholmod),
                      std::make_tuple(3, Parameterization::Quaternion, LinearSolverType::EigenLDLT),
                      std::make_tuple(2, Parameterization::Quaternion, LinearSolverType::Cholmod),
                      std::make_tuple(2, Parameterization::Quaternion, LinearSolverType::EigenLDLT)));

TEST(Optimizer, TwoPosesWithAPriorLandOnTheWeightedMean) {
  // One free pose between a fixed vertex (edge says x = 1) and a prior (says x = 2) with twice
  // the weight: the least-squares answer is x = (1 * 1 + 2 * 2) / 3 = 5/3.
  Graph g;
  g.dimension = 2;
  g.addVertex(0, true);
  g.addEdge(Edge2{0, 1, Pose2(1, 0, 0), Eigen::Matrix3d::Identity(), std::nullopt, ""});
  g.priors2.push_back({1, Pose2(2, 0, 0), 2.0 * Eigen::Matrix3d::Identity()});
  Values v;
  v.poses2[0] = Pose2();
  v.poses2[1] = Pose2(0, 0.5, 0.3);
  const OptimizationResult r = optimize(g, v);
  EXPECT_NEAR(r.values.poses2.at(1).x, 5.0 / 3.0, 1e-8);
  EXPECT_NEAR(r.values.poses2.at(1).y, 0.0, 1e-8);
  EXPECT_NEAR(r.summary.final_chi2, 1.0 * (2.0 / 3) * (2.0 / 3) + 2.0 * (1.0 / 3) * (1.0 / 3), 1e-8);
  EXPECT_EQ(r.summary.anchored_components, 0u);
}

TEST(Optimizer, PriorAloneAnchorsTheGraph) {
  Graph g;
  g.dimension = 3;
  g.addEdge(Edge3{0, 1, pose(1, 0, 0, 0.1), Matrix6d::Identity(), std::nullopt, ""});
  g.priors3.push_back({0, pose(5, 5, 0, 0), Matrix6d::Identity()});
  Values v;
  v.poses3[0] = Pose3::Identity();
  v.poses3[1] = Pose3::Identity();
  const OptimizationResult r = optimize(g, v);
  EXPECT_EQ(r.summary.anchored_components, 0u);
  EXPECT_LT(r.summary.final_chi2, 1e-12);
  EXPECT_TRUE(r.values.poses3.at(0).isApprox(pose(5, 5, 0, 0), 1e-6));
  EXPECT_TRUE(r.values.poses3.at(1).isApprox(pose(5, 5, 0, 0) * pose(1, 0, 0, 0.1), 1e-6));
}

TEST(Optimizer, NonPositiveDefiniteInformationIsProjectedCountedAndSolved) {
  Graph g = squareGraph(3);
  g.edges3[1].information(0, 0) = -1.0;                    // indefinite
  g.edges3[2].information.setZero();                       // rank 0
  g.edges3[3].information(5, 5) = 0.0;                     // rank deficient
  const OptimizationResult r = optimize(g, perturbedSquare(3));
  EXPECT_EQ(r.summary.non_pd_information, 3u);
  ASSERT_FALSE(r.summary.warnings.empty());
  EXPECT_NE(r.summary.fullReport().find("3 information matrices were not positive definite"), std::string::npos);
  EXPECT_TRUE(r.summary.usable());
  EXPECT_LT(r.summary.final_cost, r.summary.initial_cost);
}

TEST(Optimizer, AllFixedOrNoEdgesEndsAtOnce) {
  Graph g = squareGraph(2);
  for (auto& [id, fixed] : g.vertices) fixed = true;
  const OptimizationResult r = optimize(g, perturbedSquare(2));
  EXPECT_EQ(r.summary.termination, TerminationType::NoEdges);
  EXPECT_EQ(r.summary.iterations, 0);
  EXPECT_GT(r.summary.final_chi2, 0.0);
}

// Aborts after a given iteration (or ends it as a success) and keeps what it was told.
class StopAfter : public mapstation::common::Progress {
 public:
  StopAfter(int last, mapstation::common::IterationAction action) : last_(last), action_(action) {}
  mapstation::common::IterationAction iteration(const mapstation::common::Iteration& it) override {
    seen.push_back(it);
    return it.iteration == last_ ? action_ : mapstation::common::IterationAction::Continue;
  }
  std::vector<mapstation::common::Iteration> seen;

 private:
  int last_;
  mapstation::common::IterationAction action_;
};

TEST(Optimizer, ProgressCanAbortAndTheValuesAreTheLastAccepted) {
  const test::SyntheticGraph s = test::makeLoopGraph(3, 2, 20, 0.05, 0.02, 0.0, 1);
  StopAfter stop(2, mapstation::common::IterationAction::Abort);
  const OptimizationResult r = optimize(s.graph, s.odometry, {}, &stop);
  EXPECT_EQ(r.summary.termination, TerminationType::UserAbort);
  ASSERT_EQ(stop.seen.size(), 2u);
  EXPECT_NEAR(g2oChi2(s.graph, r.values), r.summary.final_chi2, 1e-9 * r.summary.final_chi2);
  EXPECT_EQ(r.summary.run().status, mapstation::common::RunStatus::Cancelled);
  EXPECT_EQ(r.summary.run().iterations_used, 2);
  EXPECT_EQ(r.summary.run().iterations_given, OptimizerOptions{}.max_iterations);
}

TEST(Optimizer, ProgressCanEndTheRunAsASuccess) {
  const test::SyntheticGraph s = test::makeLoopGraph(3, 2, 20, 0.05, 0.02, 0.0, 1);
  StopAfter stop(1, mapstation::common::IterationAction::TerminateSuccessfully);
  const OptimizationResult r = optimize(s.graph, s.odometry, {}, &stop);
  EXPECT_EQ(r.summary.termination, TerminationType::UserSuccess);
  EXPECT_EQ(r.summary.iterations, 1);
  EXPECT_TRUE(r.summary.run().converged());
}

TEST(Optimizer, EveryIterationReachesTheProgressAsData) {
  const test::SyntheticGraph s = test::makeLoopGraph(3, 2, 20, 0.05, 0.02, 0.0, 1);
  StopAfter all(-1, mapstation::common::IterationAction::Continue);
  OptimizerOptions o;
  o.max_iterations = 40;
  const OptimizationResult r = optimize(s.graph, s.odometry, o, &all);
  const Summary& summary = r.summary;
  // The last iteration (the one that stopped the run) too: the data ends at the final cost.
  ASSERT_EQ(all.seen.size(), summary.iteration_log.size());
  ASSERT_FALSE(all.seen.empty());
  for (std::size_t k = 0; k < all.seen.size(); ++k) {
    const auto& it = all.seen[k];
    const IterationSummary& logged = summary.iteration_log[k];
    EXPECT_EQ(it.solver, "posegraph");
    EXPECT_EQ(it.iteration, logged.iteration);
    EXPECT_EQ(it.max_iterations, 40);
    EXPECT_EQ(it.cost, logged.cost);
    EXPECT_EQ(it.lambda, logged.lambda);
    EXPECT_EQ(it.step_size, logged.step_norm);
    EXPECT_EQ(it.step_accepted, logged.step_accepted);
    EXPECT_DOUBLE_EQ(it.cost_before - it.cost, logged.cost_change);
    EXPECT_DOUBLE_EQ(it.fraction, it.iteration / 40.0);
    EXPECT_EQ(it.message, "iteration " + std::to_string(it.iteration) + ", chi2 " + std::to_string(logged.cost));
  }
  EXPECT_EQ(all.seen.front().cost_before, summary.initial_cost);
  EXPECT_EQ(all.seen.back().cost, summary.final_cost);
  const mapstation::common::RunSummary run = summary.run();
  EXPECT_TRUE(run.converged());
  EXPECT_EQ(run.termination, terminationName(summary.termination));
  EXPECT_EQ(run.message, summary.message);
  EXPECT_EQ(run.iterations_used, summary.iterations);
  EXPECT_EQ(run.iterations_given, 40);
  EXPECT_EQ(run.threads_used, summary.threads_used);
  EXPECT_EQ(run.seconds, summary.total_seconds);
  EXPECT_EQ(run.phases.size(), 5u);
}

TEST(Optimizer, ACancelledProgressAbortsByDefault) {
  struct CancelledProgress : mapstation::common::Progress {
    bool cancelled() const override { return true; }
  } cancelled;
  const test::SyntheticGraph s = test::makeLoopGraph(3, 2, 20, 0.05, 0.02, 0.0, 1);
  const OptimizationResult r = optimize(s.graph, s.odometry, {}, &cancelled);
  EXPECT_EQ(r.summary.termination, TerminationType::UserAbort);
  EXPECT_EQ(r.summary.iterations, 1);
}

TEST(Optimizer, ThreadsAndSolversGiveTheSameAnswer) {
  const test::SyntheticGraph s = test::makeLoopGraph(3, 3, 30, 0.05, 0.02, 0.0, 2);
  OptimizerOptions one;
  one.threads = 1;
  OptimizerOptions two;
  two.threads = 2;
  two.linear_solver = LinearSolverType::EigenLDLT;
  const OptimizationResult a = optimize(s.graph, s.odometry, one);
  const OptimizationResult b = optimize(s.graph, s.odometry, two);
  EXPECT_EQ(a.summary.threads_used, 1);
  EXPECT_EQ(b.summary.threads_used, 2);
  EXPECT_NEAR(a.summary.final_chi2, b.summary.final_chi2, 1e-8 * a.summary.final_chi2);
}

// The outlier test: 10 % of the loop closures are gross outliers. Without a kernel they
// wreck the map; Huber and Cauchy keep the ATE within 2x of the outlier-free solution, and every
// planted outlier is listed as suspect.
class PlantedOutlierTest : public ::testing::TestWithParam<std::tuple<int, RobustKernelType>> {};

TEST_P(PlantedOutlierTest, RobustKernelKeepsTheAteAndFlagsTheOutliers) {
  const auto [dimension, kernel] = GetParam();
  const test::SyntheticGraph clean = test::makeLoopGraph(dimension, 3, 60, 0.03, 0.01, 0.0, 42);
  const test::SyntheticGraph dirty = test::makeLoopGraph(dimension, 3, 60, 0.03, 0.01, 0.10, 42);
  ASSERT_GE(dirty.outlier_edges.size(), 5u);
  const double ate_clean = test::translationRmse(clean.truth, optimize(clean.graph, clean.odometry).values);
  const double ate_plain = test::translationRmse(dirty.truth, optimize(dirty.graph, dirty.odometry).values);
  OptimizerOptions robust;
  robust.robust = {kernel, 3.0};
  const OptimizationResult r = optimize(dirty.graph, dirty.odometry, robust);
  const double ate_robust = test::translationRmse(dirty.truth, r.values);
  EXPECT_LT(ate_robust, 2.0 * ate_clean) << "clean " << ate_clean << " m, plain " << ate_plain << " m";
  EXPECT_GT(ate_plain, 2.0 * ate_clean) << "the outliers should hurt without a kernel";
  std::vector<std::size_t> suspects;
  for (const Suspect& s : r.summary.suspects) suspects.push_back(s.edge);
  for (std::size_t e : dirty.outlier_edges) {
    EXPECT_NE(std::find(suspects.begin(), suspects.end(), e), suspects.end()) << "outlier edge " << e << " not flagged";
  }
  // Few inliers flagged: at most a couple beyond the planted ones.
  EXPECT_LE(suspects.size(), dirty.outlier_edges.size() + 3);
}

INSTANTIATE_TEST_SUITE_P(KernelsAndDimensions, PlantedOutlierTest,
                         ::testing::Values(std::make_tuple(3, RobustKernelType::Cauchy),
                                           std::make_tuple(3, RobustKernelType::Huber),
                                           std::make_tuple(2, RobustKernelType::Cauchy),
                                           std::make_tuple(2, RobustKernelType::Huber)));

TEST(Initialization, ChordalRecoversNoiseFreeGraphsExactly) {
  for (int dimension : {2, 3}) {
    const test::SyntheticGraph s = test::makeLoopGraph(dimension, 2, 25, 1e-9, 1e-9, 0.0, 3);
    const Values chordal = chordalInitialization(s.graph, s.truth);
    EXPECT_LT(test::translationRmse(s.truth, chordal), 1e-6) << dimension << "D";
    const Values odometry = odometryInitialization(s.graph, s.truth);
    EXPECT_LT(test::translationRmse(s.truth, odometry), 1e-6) << dimension << "D";
  }
}

TEST(Initialization, ChordalBeatsOdometryOnANoisyLoop) {
  const test::SyntheticGraph s = test::makeLoopGraph(3, 3, 60, 0.05, 0.03, 0.0, 9);
  const double chordal = g2oChi2(s.graph, chordalInitialization(s.graph, s.truth));
  const double odometry = g2oChi2(s.graph, odometryInitialization(s.graph, s.truth));
  EXPECT_LT(chordal, odometry);
}

TEST(Initialization, SpanningTreeBridgesAChainGap) {
  // 0 -> 1, (no 1 -> 2), 0 -> 2, 2 -> 3: vertex 2 is reached through the other edge.
  Graph g;
  g.dimension = 2;
  g.addEdge(Edge2{0, 1, Pose2(1, 0, 0), Eigen::Matrix3d::Identity(), std::nullopt, ""});
  g.addEdge(Edge2{0, 2, Pose2(2, 0, 0), Eigen::Matrix3d::Identity(), std::nullopt, ""});
  g.addEdge(Edge2{2, 3, Pose2(1, 0, M_PI / 2), Eigen::Matrix3d::Identity(), std::nullopt, ""});
  const Values v = odometryInitialization(g);
  EXPECT_NEAR(v.poses2.at(3).x, 3.0, 1e-12);
  EXPECT_NEAR(v.poses2.at(3).theta, M_PI / 2, 1e-12);
}

TEST(Initialization, DisconnectedGraphIsAClearError) {
  Graph g;
  g.dimension = 3;
  g.addEdge(Edge3{0, 1, Pose3::Identity(), Matrix6d::Identity(), std::nullopt, ""});
  g.addEdge(Edge3{5, 6, Pose3::Identity(), Matrix6d::Identity(), std::nullopt, ""});
  try {
    chordalInitialization(g);
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("not connected: 2 vertices"), std::string::npos) << e.what();
  }
  EXPECT_THROW(odometryInitialization(g), std::invalid_argument);
}

TEST(Optimizer, DisconnectedPartsGetOneAnchorEach) {
  Graph g;
  g.dimension = 2;
  g.addEdge(Edge2{0, 1, Pose2(1, 0, 0), Eigen::Matrix3d::Identity(), std::nullopt, ""});
  g.addEdge(Edge2{5, 6, Pose2(0, 1, 0), Eigen::Matrix3d::Identity(), std::nullopt, ""});
  Values v;
  for (VertexId id : {0, 1, 5, 6}) v.poses2[id] = Pose2(0.1 * id, 0, 0);
  const OptimizationResult r = optimize(g, v);
  EXPECT_EQ(r.summary.anchored_components, 2u);
  EXPECT_LT(r.summary.final_chi2, 1e-12);
  EXPECT_NEAR(r.values.poses2.at(6).y, 1.0, 1e-9);
}

TEST(Optimizer, BadInputsAreClearErrors) {
  const Graph g = squareGraph(3);
  Values missing = perturbedSquare(3);
  missing.poses3.erase(2);
  EXPECT_THROW(
      {
        try {
          optimize(g, missing);
        } catch (const std::invalid_argument& e) {
          EXPECT_NE(std::string(e.what()).find("no pose for vertex 2"), std::string::npos) << e.what();
          throw;
        }
      },
      std::invalid_argument);
  Graph self = g;
  self.edges3.push_back(Edge3{1, 1, Pose3::Identity(), Matrix6d::Identity(), std::nullopt, ""});
  EXPECT_THROW(optimize(self, perturbedSquare(3)), std::invalid_argument);
  Graph nan = g;
  nan.edges3[0].information(1, 1) = std::nan("");
  EXPECT_THROW(optimize(nan, perturbedSquare(3)), std::invalid_argument);
  Values nan_pose = perturbedSquare(3);
  nan_pose.poses3[1].translation().x() = std::nan("");
  EXPECT_THROW(optimize(g, nan_pose), std::invalid_argument);
  OptimizerOptions bad;
  bad.function_tolerance = -1.0;
  try {
    optimize(g, perturbedSquare(3), bad);
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("function_tolerance"), std::string::npos) << e.what();
  }
  bad = {};
  bad.robust.scale = 0.0;
  EXPECT_THROW(optimize(g, perturbedSquare(3), bad), std::invalid_argument);
  Graph wrong_dimension = g;
  wrong_dimension.dimension = 4;
  EXPECT_THROW(optimize(wrong_dimension, perturbedSquare(3)), std::invalid_argument);
}

TEST(RobustKernel, RhoAndWeightAreConsistent) {
  for (RobustKernelType type : {RobustKernelType::None, RobustKernelType::Huber, RobustKernelType::Cauchy}) {
    const RobustKernel k{type, 2.0};
    for (double s : {0.5, 3.0, 4.0, 10.0, 100.0}) {
      const double h = 1e-6;
      EXPECT_NEAR((k.rho(s + h) - k.rho(s - h)) / (2 * h), k.weight(s), 1e-6) << robustKernelName(type) << " s " << s;
      EXPECT_LE(k.rho(s), s + 1e-12);
    }
    EXPECT_EQ(robustKernelFromName(robustKernelName(type)), type);
  }
}

}  // namespace
}  // namespace mapstation::posegraph
