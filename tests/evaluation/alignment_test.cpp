#include <gtest/gtest.h>

#include <random>

#include "mapstation/evaluation/alignment.hpp"
#include "mapstation/evaluation/evaluation_error.hpp"
#include "synthetic_trajectories.hpp"

using namespace mapstation;
using namespace mapstation::evaluation;

namespace {

std::vector<Eigen::Vector3d> randomPoints(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> d(0.0, 5.0);
  std::vector<Eigen::Vector3d> points(n);
  for (auto& p : points) p = Eigen::Vector3d(d(rng), d(rng), d(rng));
  return points;
}

}  // namespace

TEST(Umeyama, RecoversKnownSimilarityExactly) {
  const auto source = randomPoints(50, 3);
  const geometry::Pose3 T = test::someRigidTransform();
  const double scale = 2.5;
  std::vector<Eigen::Vector3d> target;
  for (const auto& p : source) target.push_back(scale * (T.linear() * p) + T.translation());

  const Alignment sim3 = umeyamaAlignment(source, target, true);
  EXPECT_EQ(sim3.mode, AlignmentMode::Sim3);
  EXPECT_NEAR(sim3.scale, scale, 1e-12);
  EXPECT_LT((sim3.transform.linear() - T.linear()).norm(), 1e-12);
  EXPECT_LT((sim3.transform.translation() - T.translation()).norm(), 1e-10);
  EXPECT_FALSE(sim3.degenerate);
  EXPECT_EQ(sim3.pairs_used, 50u);

  // Without scale the rotation is still exact (it does not depend on the scale); the scale stays 1.
  const Alignment se3 = umeyamaAlignment(source, target, false);
  EXPECT_EQ(se3.scale, 1.0);
  EXPECT_LT((se3.transform.linear() - T.linear()).norm(), 1e-12);
}

TEST(Umeyama, LeastSquaresUnderNoiseAndNeverAReflection) {
  auto source = randomPoints(200, 4);
  const geometry::Pose3 T = test::someRigidTransform();
  std::mt19937 rng(9);
  std::normal_distribution<double> noise(0.0, 0.01);
  std::vector<Eigen::Vector3d> target;
  for (const auto& p : source) target.push_back(T * p + Eigen::Vector3d(noise(rng), noise(rng), noise(rng)));
  const Alignment a = umeyamaAlignment(source, target, false);
  EXPECT_NEAR(a.transform.linear().determinant(), 1.0, 1e-12);
  EXPECT_LT(geometry::rotationAngle(a.transform.linear().transpose() * T.linear()), 1e-3);
  EXPECT_LT((a.transform.translation() - T.translation()).norm(), 1e-2);

  // Mirrored target: the best proper rotation, not a reflection.
  std::vector<Eigen::Vector3d> mirrored;
  for (const auto& p : source) mirrored.push_back(Eigen::Vector3d(-p.x(), p.y(), p.z()));
  EXPECT_NEAR(umeyamaAlignment(source, mirrored, false).transform.linear().determinant(), 1.0, 1e-12);
}

TEST(Umeyama, FlagsCollinearPointsAndRejectsImpossibleInputs) {
  const auto line = test::straightLine(20, 1.0);
  std::vector<Eigen::Vector3d> points;
  for (const auto& p : line) points.push_back(p.pose.translation());
  std::vector<Eigen::Vector3d> shifted;
  for (const auto& p : points) shifted.push_back(p + Eigen::Vector3d(0.0, 3.0, 0.0));
  const Alignment a = umeyamaAlignment(points, shifted, false);
  EXPECT_TRUE(a.degenerate);
  // Still an exact fit of the positions.
  for (std::size_t i = 0; i < points.size(); ++i) {
    EXPECT_LT((a.transform * points[i] - shifted[i]).norm(), 1e-9);
  }

  EXPECT_THROW(umeyamaAlignment({}, {}, false), EvaluationError);
  EXPECT_THROW(umeyamaAlignment(points, {points[0]}, false), EvaluationError);
  const std::vector<Eigen::Vector3d> same(5, Eigen::Vector3d(1, 2, 3));
  EXPECT_THROW(umeyamaAlignment(same, same, true), EvaluationError);
}

TEST(Alignment, ApplyMovesPosesIntoTheReferenceFrame) {
  const auto reference = test::windingTrajectory(100);
  const geometry::Pose3 T = test::someRigidTransform();
  // The estimate lives in a frame where reference = T_inv applied; alignment must find T back.
  const auto estimate = test::transformed(reference, T.inverse(), 1.0);
  const Alignment a = alignTrajectory(reference, estimate, AlignmentMode::SE3);
  const auto aligned = a.apply(estimate);
  for (std::size_t i = 0; i < reference.size(); ++i) {
    EXPECT_LT((aligned[i].pose.matrix() - reference[i].pose.matrix()).norm(), 1e-9) << i;
  }
  EXPECT_EQ(alignTrajectory(reference, estimate, AlignmentMode::None).transform.matrix(),
            geometry::Pose3::Identity().matrix());
  EXPECT_THROW(alignTrajectory(reference, test::windingTrajectory(99), AlignmentMode::SE3), EvaluationError);
}

TEST(Alignment, ModeNamesRoundTrip) {
  for (const AlignmentMode m : {AlignmentMode::None, AlignmentMode::SE3, AlignmentMode::Sim3}) {
    EXPECT_EQ(alignmentModeFromName(alignmentModeName(m)), m);
  }
  EXPECT_FALSE(alignmentModeFromName("sim2").has_value());
}
