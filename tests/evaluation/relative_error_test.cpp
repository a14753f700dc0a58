#include <gtest/gtest.h>

#include "mapstation/evaluation/evaluation_error.hpp"
#include "mapstation/evaluation/relative_error.hpp"
#include "synthetic_trajectories.hpp"

using namespace mapstation;
using namespace mapstation::evaluation;

namespace {

std::vector<std::pair<std::size_t, std::size_t>> asPairs(const std::vector<PosePair>& pairs) {
  std::vector<std::pair<std::size_t, std::size_t>> out;
  for (const auto& p : pairs) out.emplace_back(p.first, p.second);
  return out;
}

}  // namespace

TEST(RelativeErrorPairs, ConsecutiveInMetresCutsThePathEachDelta) {
  // 1 m steps: the walked distance reaches 3 m at index 3, then again at 6 and 9.
  const auto line = test::straightLine(11, 1.0);
  RelativeErrorOptions o;
  o.delta = 3.0;
  using P = std::vector<std::pair<std::size_t, std::size_t>>;
  EXPECT_EQ(asPairs(selectPosePairs(line, o)), (P{{3, 6}, {6, 9}}));
  // 1.5 m steps and delta 2: >= 2 is reached after two steps each time (3 m), never carrying over.
  EXPECT_EQ(asPairs(selectPosePairs(test::straightLine(7, 1.5), RelativeErrorOptions{2.0})),
            (P{{2, 4}, {4, 6}}));
  o.delta = 20.0;
  EXPECT_TRUE(selectPosePairs(line, o).empty());
}

TEST(RelativeErrorPairs, FramesAndAllPairs) {
  const auto line = test::straightLine(8, 1.0);
  using P = std::vector<std::pair<std::size_t, std::size_t>>;
  RelativeErrorOptions frames;
  frames.unit = DeltaUnit::Frames;
  frames.delta = 3;
  EXPECT_EQ(asPairs(selectPosePairs(line, frames)), (P{{0, 3}, {3, 6}}));
  frames.pairs = PairSelection::AllPairs;
  EXPECT_EQ(asPairs(selectPosePairs(line, frames)), (P{{0, 3}, {1, 4}, {2, 5}, {3, 6}, {4, 7}}));

  // All pairs in metres: nearest to delta within 10 %; with 1 m steps, delta 2.05 -> j = i + 2.
  RelativeErrorOptions metres;
  metres.pairs = PairSelection::AllPairs;
  metres.delta = 2.05;
  EXPECT_EQ(asPairs(selectPosePairs(line, metres)),
            (P{{0, 2}, {1, 3}, {2, 4}, {3, 5}, {4, 6}, {5, 7}}));
  // delta 2.5 is 0.5 m from every candidate, beyond the 0.25 m tolerance: no pair.
  metres.delta = 2.5;
  EXPECT_TRUE(selectPosePairs(line, metres).empty());
}

TEST(RelativeErrorPairs, StandstillKeepsTheEarliestMatch) {
  // Positions 0,1,2,2,2,3: from 0 with delta 2, indices 2,3,4 are all exactly 2 m along; take 2.
  geometry::Trajectory t = test::straightLine(6, 1.0);
  t[3].pose.translation().x() = 2.0;
  t[4].pose.translation().x() = 2.0;
  t[5].pose.translation().x() = 3.0;
  RelativeErrorOptions o;
  o.pairs = PairSelection::AllPairs;
  o.delta = 2.0;
  const auto pairs = selectPosePairs(t, o);
  ASSERT_FALSE(pairs.empty());
  EXPECT_EQ(pairs[0].first, 0u);
  EXPECT_EQ(pairs[0].second, 2u);
}

TEST(RelativeError, PerfectEstimateInAnotherFrameHasZeroError) {
  const auto reference = test::windingTrajectory(300);
  const auto estimate = test::transformed(reference, test::someRigidTransform(), 1.0);
  const RelativeErrorResult r = relativeError(reference, estimate);
  ASSERT_TRUE(r.available());
  EXPECT_GT(r.pairs.size(), 10u);
  EXPECT_LT(r.translation_m.max, 1e-9);
  EXPECT_LT(r.rotation_deg.max, 1e-6);
}

TEST(RelativeError, KnownPerStepErrorGivesKnownRmse) {
  // Every estimated step is 1.1 m instead of 1 m: over delta 5 frames the error is 0.5 m.
  const auto reference = test::straightLine(21, 1.0);
  const auto estimate = test::straightLine(21, 1.1);
  RelativeErrorOptions o;
  o.unit = DeltaUnit::Frames;
  o.delta = 5;
  const RelativeErrorResult r = relativeError(reference, estimate, o);
  ASSERT_EQ(r.pairs.size(), 4u);
  EXPECT_NEAR(r.translation_m.rmse, 0.5, 1e-12);
  EXPECT_NEAR(r.translation_m.median, 0.5, 1e-12);
  EXPECT_NEAR(r.rotation_deg.rmse, 0.0, 1e-12);
  // On the estimate's (longer) path, delta 5.45 m is reached after 5 steps (5.5 m); on the
  // reference it takes 6 (6 m).
  RelativeErrorOptions on_estimate;
  on_estimate.delta = 5.45;
  on_estimate.pairs_on_estimate = true;
  EXPECT_EQ(relativeError(reference, estimate, on_estimate).pairs.size(), 3u);
  on_estimate.pairs_on_estimate = false;
  EXPECT_EQ(relativeError(reference, estimate, on_estimate).pairs.size(), 2u);
}

TEST(RelativeError, RejectsInvalidOptionsAndSizeMismatch) {
  const auto t = test::straightLine(10, 1.0);
  RelativeErrorOptions o;
  o.delta = 0.0;
  EXPECT_THROW(relativeError(t, t, o), EvaluationError);
  o.delta = 2.5;
  o.unit = DeltaUnit::Frames;
  EXPECT_FALSE(o.validate().empty());
  EXPECT_THROW(relativeError(t, test::straightLine(9, 1.0)), EvaluationError);
  const RelativeErrorResult none = relativeError(t, t, RelativeErrorOptions{100.0});
  EXPECT_FALSE(none.available());
  EXPECT_EQ(none.translation_m.count, 0u);
}
