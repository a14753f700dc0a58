// The joint refinement on the synthetic room and the simulated garage: perturbed poses come back
// to the truth, the result does not depend on the thread count, priors hold a scan that the map
// cannot place, the caller can stop it, and bad input is refused with a clear message.
#include <gtest/gtest.h>

#include "mapstation/refine/map_quality.hpp"
#include "mapstation/refine/multiview_ndt.hpp"
#include "synthetic_scans.hpp"

namespace mr = mapstation::refine;
using mapstation::geometry::Pose3;
using mapstation::test::perturbed;
using mapstation::test::poseErrors;

namespace {

mr::RefineProblem problemOf(const mapstation::test::SyntheticScans& data, const std::vector<Pose3>& start) {
  mr::RefineProblem p;
  p.scans = data.scans;
  p.poses = start;
  return p;
}

}  // namespace

TEST(MultiviewNdt, RecoversPerturbedPosesInTheRoom) {
  const auto room = mapstation::test::roomScans(6, 15000, 0.01, 5);
  const auto start = perturbed(room.truth, 0.10, 1.0, 11);
  ASSERT_GT(poseErrors(start, room.truth).translation_rmse, 0.05);
  mr::RefineOptions o;
  o.threads = 2;
  o.max_iterations = 50;
  const mr::RefineResult r = mr::refinePoses(problemOf(room, start), o);
  const auto e = poseErrors(r.poses, room.truth);
  EXPECT_TRUE(r.converged) << r.summary();
  EXPECT_LT(e.translation_rmse, 0.005) << r.summary();
  EXPECT_LT(e.rotation_rmse_deg, 0.05) << r.summary();
  EXPECT_LT(r.final_cost, r.initial_cost);
  EXPECT_EQ(r.history.size(), static_cast<std::size_t>(r.iterations));
  EXPECT_EQ(r.poses[0].matrix(), room.truth[0].matrix());  // the fixed scan stays put
}

TEST(MultiviewNdt, RecoversPerturbedPosesOfTheSimulatedGarage) {
  // Ten Avia scans 0.4 s apart while walking, every 2nd point: 10 cm / 1 degree off.
  const auto garage = mapstation::test::garageScans(10, 2.6, 0.4, 2);
  const auto start = perturbed(garage.truth, 0.10, 1.0, 21);
  mr::RefineOptions o;
  o.max_iterations = 40;
  const mr::RefineResult r = mr::refinePoses(problemOf(garage, start), o);
  const auto e = poseErrors(r.poses, garage.truth);
  // The goal: 1 cm / 0.05 degree ATE.
  EXPECT_LT(e.translation_rmse, 0.01) << r.summary() << " ATE " << e.translation_rmse;
  EXPECT_LT(e.rotation_rmse_deg, 0.05) << r.summary() << " rot " << e.rotation_rmse_deg;
  // The map is sharper than the perturbed one.
  const mr::MapQuality before = mr::measureMapQuality(garage.scans, start);
  const mr::MapQuality after = mr::measureMapQuality(garage.scans, r.poses);
  EXPECT_LT(after.mean_map_entropy, before.mean_map_entropy);
  EXPECT_LT(after.mean_plane_thickness, 0.7 * before.mean_plane_thickness);
}

TEST(MultiviewNdt, SameResultOnOneAndTwoThreads) {
  const auto room = mapstation::test::roomScans(4, 8000, 0.01, 7);
  const auto start = perturbed(room.truth, 0.05, 0.5, 3);
  mr::RefineOptions o;
  o.max_iterations = 5;
  o.threads = 1;
  const mr::RefineResult one = mr::refinePoses(problemOf(room, start), o);
  o.threads = 2;
  const mr::RefineResult two = mr::refinePoses(problemOf(room, start), o);
  EXPECT_EQ(one.threads_used, 1);
  EXPECT_EQ(two.threads_used, 2);
  ASSERT_EQ(one.iterations, two.iterations);
  for (std::size_t i = 0; i < one.poses.size(); ++i) EXPECT_EQ(one.poses[i].matrix(), two.poses[i].matrix());
  EXPECT_EQ(one.final_cost, two.final_cost);
}

TEST(MultiviewNdt, PriorsHoldAScanTheMapCannotPlace) {
  // Scan 2 has no points: only its priors to scans 1 and 3 say where it is.
  auto room = mapstation::test::roomScans(4, 8000, 0.01, 9);
  room.scans[2].clear();
  auto start = perturbed(room.truth, 0.05, 0.5, 4);
  start[2] = room.truth[2];
  mr::RefineProblem p = problemOf(room, start);
  for (std::size_t i = 0; i + 1 < room.truth.size(); ++i) {
    mr::RelativePosePrior prior;
    prior.from = i;
    prior.to = i + 1;
    prior.measurement = room.truth[i].inverse() * room.truth[i + 1];
    prior.information = mr::Matrix6d::Identity() * 100.0;
    p.priors.push_back(prior);
  }
  const mr::RefineResult r = mr::refinePoses(p, mr::RefineOptions{});
  const auto e = poseErrors(r.poses, room.truth);
  EXPECT_LT(e.translation_max, 0.01) << r.summary();
}

TEST(MultiviewNdt, TheCallbackCanStopIt) {
  const auto room = mapstation::test::roomScans(3, 5000, 0.01, 2);
  const auto start = perturbed(room.truth, 0.05, 0.5, 5);
  // Stops after the second iteration and keeps what it was told.
  struct StopAfterTwo : mapstation::common::Progress {
    mapstation::common::IterationAction iteration(const mapstation::common::Iteration& it) override {
      seen.push_back(it);
      return seen.size() < 2 ? mapstation::common::IterationAction::Continue : mapstation::common::IterationAction::Abort;
    }
    std::vector<mapstation::common::Iteration> seen;
  } stop;
  const mr::RefineResult r = mr::refinePoses(problemOf(room, start), mr::RefineOptions{}, &stop);
  ASSERT_EQ(stop.seen.size(), 2u);
  EXPECT_EQ(r.iterations, 2);
  EXPECT_EQ(r.termination, mr::RefineTermination::Cancelled);
  EXPECT_FALSE(r.converged);
  // The iterations as data: the same figures as the history.
  for (std::size_t k = 0; k < 2; ++k) {
    const auto& it = stop.seen[k];
    EXPECT_EQ(it.solver, "refine");
    EXPECT_EQ(it.iteration, static_cast<int>(k) + 1);
    EXPECT_EQ(it.max_iterations, mr::RefineOptions{}.max_iterations);
    EXPECT_EQ(it.cost_before, r.history[k].cost_before);
    EXPECT_EQ(it.cost, r.history[k].cost_after);
    EXPECT_EQ(it.lambda, r.history[k].lambda);
    EXPECT_EQ(it.step_accepted, r.history[k].accepted);
    EXPECT_EQ(it.step_size, r.history[k].max_translation_step);
    EXPECT_EQ(it.message, "iteration " + std::to_string(k + 1) + " of " + std::to_string(it.max_iterations));
  }
  const mapstation::common::RunSummary run = r.run();
  EXPECT_EQ(run.status, mapstation::common::RunStatus::Cancelled);
  EXPECT_EQ(run.iterations_used, 2);
  EXPECT_EQ(run.iterations_given, mr::RefineOptions{}.max_iterations);
  EXPECT_EQ(run.message, r.message);
  EXPECT_EQ(run.seconds, r.seconds_total);
}

TEST(MultiviewNdt, ScansThatShareNoBucketGiveNoTerms) {
  mr::RefineProblem p;
  p.scans = {{Eigen::Vector3d(0, 0, 0)}, {Eigen::Vector3d(5, 5, 5)}};
  p.poses = {Pose3::Identity(), Pose3::Identity()};
  const mr::RefineResult r = mr::refinePoses(p, mr::RefineOptions{});
  EXPECT_EQ(r.termination, mr::RefineTermination::NoTerms);
  EXPECT_FALSE(r.converged);
  EXPECT_EQ(r.poses[1].matrix(), Pose3::Identity().matrix());
  // One scan: nothing to do, and it says so.
  p.scans.pop_back();
  p.poses.pop_back();
  const mr::RefineResult single = mr::refinePoses(p, mr::RefineOptions{});
  EXPECT_TRUE(single.converged);
  EXPECT_NE(single.message.find("one scan"), std::string::npos);
}

TEST(MultiviewNdt, RefusesBadOptionsAndProblems) {
  mr::RefineProblem p;
  p.scans = {{Eigen::Vector3d(0, 0, 0)}, {Eigen::Vector3d(1, 0, 0)}};
  p.poses = {Pose3::Identity(), Pose3::Identity()};
  auto message = [&](const mr::RefineProblem& problem, const mr::RefineOptions& o) {
    try {
      mr::refinePoses(problem, o);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  mr::RefineOptions o;
  o.bucket_size = 0.0;
  EXPECT_NE(message(p, o).find("bucket_size"), std::string::npos);
  o = {};
  o.partition_size = 100.0;
  EXPECT_NE(message(p, o).find("partition_size"), std::string::npos);
  o = {};
  o.eigenvalue_ratio = 0.0;
  o.min_variance = 0.0;
  EXPECT_NE(message(p, o).find("eigenvalue_ratio"), std::string::npos);
  o = {};
  o.threads = -1;
  EXPECT_NE(message(p, o).find("threads"), std::string::npos);
  mr::RefineProblem q = p;
  q.poses.pop_back();
  EXPECT_NE(message(q, {}).find("2 scans but 1 poses"), std::string::npos);
  q = p;
  q.fixed_scan = 2;
  EXPECT_NE(message(q, {}).find("fixed_scan"), std::string::npos);
  q = p;
  q.scans[1][0].x() = std::numeric_limits<double>::infinity();
  EXPECT_NE(message(q, {}).find("scan 1 has a non-finite point"), std::string::npos);
  q = p;
  q.priors.push_back({0, 5, Pose3::Identity(), mr::Matrix6d::Identity()});
  EXPECT_NE(message(q, {}).find("prior 0"), std::string::npos);
  q = p;
  q.priors.push_back({0, 1, Pose3::Identity(), -mr::Matrix6d::Identity()});
  EXPECT_NE(message(q, {}).find("positive semi-definite"), std::string::npos);
}
