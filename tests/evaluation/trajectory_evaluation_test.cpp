#include <gtest/gtest.h>

#include <random>

#include "mapstation/evaluation/evaluation_error.hpp"
#include "mapstation/evaluation/trajectory_evaluation.hpp"
#include "synthetic_trajectories.hpp"

using namespace mapstation;
using namespace mapstation::evaluation;

namespace {

EvaluationOptions withAlignment(AlignmentMode mode) {
  EvaluationOptions o;
  o.alignment = mode;
  return o;
}

}  // namespace

TEST(TrajectoryEvaluation, RigidlyMovedCopyAlignsToZeroWithSE3) {
  const auto reference = test::windingTrajectory(400);
  const auto estimate = test::transformed(reference, test::someRigidTransform(), 1.0);
  const EvaluationResult r = evaluateTrajectory(reference, estimate, withAlignment(AlignmentMode::SE3));
  EXPECT_EQ(r.associated_pairs, 400u);
  EXPECT_LT(r.ate.translation_m.max, 1e-9);
  EXPECT_LT(r.ate.rotation_deg.max, 1e-6);
  EXPECT_NEAR(r.alignment.scale, 1.0, 0.0);
  // The found alignment is the inverse of the applied transform.
  const geometry::Pose3 undo = test::someRigidTransform().inverse();
  EXPECT_LT((r.alignment.transform.matrix() - undo.matrix()).norm(), 1e-9);
  EXPECT_TRUE(r.rpe.available());
  EXPECT_LT(r.rpe.translation_m.max, 1e-9);

  // Without alignment the same copy is far off.
  const EvaluationResult raw = evaluateTrajectory(reference, estimate, withAlignment(AlignmentMode::None));
  EXPECT_GT(raw.ate.translation_m.rmse, 5.0);
  EXPECT_LT(raw.rpe.translation_m.max, 1e-9);  // relative motion does not see the frame change
}

TEST(TrajectoryEvaluation, ScaledCopyNeedsSim3AndReportsTheScale) {
  const auto reference = test::windingTrajectory(400);
  const double scale = 0.37;  // e.g. a monocular estimate in arbitrary units
  const auto estimate = test::transformed(reference, test::someRigidTransform(), scale);

  const EvaluationResult sim3 = evaluateTrajectory(reference, estimate, withAlignment(AlignmentMode::Sim3));
  EXPECT_NEAR(sim3.alignment.scale, 1.0 / scale, 1e-9);
  EXPECT_LT(sim3.ate.translation_m.max, 1e-8);
  EXPECT_LT(sim3.rpe.translation_m.max, 1e-8);  // RPE runs on the scale-corrected estimate
  ASSERT_TRUE(sim3.kitti.available);
  EXPECT_LT(sim3.kitti.t_rel_pct, 1e-8);

  const EvaluationResult se3 = evaluateTrajectory(reference, estimate, withAlignment(AlignmentMode::SE3));
  EXPECT_EQ(se3.alignment.scale, 1.0);
  EXPECT_GT(se3.ate.translation_m.rmse, 10.0);
}

TEST(TrajectoryEvaluation, NoisyEstimateGivesTheNoiseLevel) {
  const auto reference = test::windingTrajectory(2000);
  auto estimate = test::transformed(reference, test::someRigidTransform(), 1.0);
  std::mt19937 rng(5);
  const double sigma = 0.05;  // per axis
  std::normal_distribution<double> noise(0.0, sigma);
  for (auto& p : estimate) p.pose.translation() += Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
  const EvaluationResult r = evaluateTrajectory(reference, estimate);
  // |3D isotropic noise| has rms sigma * sqrt(3); the alignment absorbs only 6 of 6000 dofs.
  EXPECT_NEAR(r.ate.translation_m.rmse, sigma * std::sqrt(3.0), 0.05 * sigma * std::sqrt(3.0));
}

TEST(TrajectoryEvaluation, TimestampAssociationWithJitterAndDroppedPoses) {
  const auto reference = test::windingTrajectory(300);
  geometry::Trajectory estimate;
  for (std::size_t i = 0; i < reference.size(); ++i) {
    if (i % 7 == 3) continue;  // the estimator skipped some frames
    geometry::StampedPose p = reference[i];
    p.t += (i % 2 ? 0.004 : -0.003);
    estimate.push_back(p);
  }
  const EvaluationResult r = evaluateTrajectory(reference, estimate);
  EXPECT_EQ(r.associated_pairs, estimate.size());
  EXPECT_NEAR(r.max_time_difference_s, 0.004, 1e-9);
  EXPECT_LT(r.ate.translation_m.max, 1e-9);
  EXPECT_NE(r.summary().find("ATE 0.0000 m (se3, " + std::to_string(estimate.size()) + " pairs)"),
            std::string::npos)
      << r.summary();
}

TEST(TrajectoryEvaluation, InvalidInputsFailClearly) {
  const auto reference = test::windingTrajectory(50);
  EvaluationOptions by_index;
  by_index.association.method = AssociationMethod::ByIndex;
  try {
    evaluateTrajectory(reference, test::windingTrajectory(49), by_index);
    FAIL() << "count mismatch accepted";
  } catch (const EvaluationError& e) {
    EXPECT_NE(std::string(e.what()).find("50 poses and the estimate 49"), std::string::npos) << e.what();
  }
  auto broken = reference;
  broken[10].pose.translation().x() = std::numeric_limits<double>::infinity();
  EXPECT_THROW(evaluateTrajectory(reference, broken), EvaluationError);
  EXPECT_THROW(evaluateTrajectory(reference, geometry::Trajectory{}), EvaluationError);
  EXPECT_THROW(evaluateTrajectory(test::windingTrajectory(2), test::windingTrajectory(2)), EvaluationError);
  EvaluationOptions bad;
  bad.rpe.delta = -1.0;
  EXPECT_NE(bad.validate().find("rpe"), std::string::npos);
  EXPECT_THROW(evaluateTrajectory(reference, reference, bad), EvaluationError);
}

TEST(TrajectoryEvaluation, ShortPathHasNoKittiDriftButStillAteAndRpe) {
  const auto reference = test::windingTrajectory(60);  // ~70 m
  const EvaluationResult r = evaluateTrajectory(reference, reference);
  EXPECT_FALSE(r.kitti.available);
  EXPECT_FALSE(r.kitti.message.empty());
  EXPECT_TRUE(r.rpe.available());
  EXPECT_NE(r.summary().find("KITTI n/a"), std::string::npos);
  EvaluationOptions no_kitti;
  no_kitti.compute_kitti_drift = false;
  EXPECT_FALSE(evaluateTrajectory(test::windingTrajectory(300), test::windingTrajectory(300), no_kitti)
                   .kitti.available);
}
