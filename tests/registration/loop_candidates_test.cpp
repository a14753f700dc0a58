// Loop proposal on simulated garage scans: a revisit with a drifted pose estimate is found and
// corrected; pairs close in time, far apart in space, already known or the same revisit as a known
// (rejected) loop are not proposed; the session cap holds; extra pairs with their own guesses
// (place recognition) go the same way.
#include <gtest/gtest.h>

#include <cmath>

#include "garage_scan.hpp"
#include "mapstation/registration/loop_candidates.hpp"

namespace reg = mapstation::registration;
namespace mt = mapstation::test;
using mapstation::geometry::Pose3;

namespace {

using Drive = mt::GarageRevisitDrive;

// The late scans' estimates carry a drift of 0.4 m and 2 deg.
Drive drive() {
  const Pose3 drift = mt::randomPose(2.0, 0.4, 3);
  return mt::garageRevisitDrive([&](const Pose3& truth) { return Pose3(truth * drift); }, 2);
}

reg::LoopCandidateOptions options() {
  reg::LoopCandidateOptions o;
  o.search_radius = 6.0;
  o.min_time_separation = 10.0;
  o.registration.voxel_size = 0.15;
  o.registration.icp.correspondence_distances = {2.0, 1.0, 0.3};
  return o;
}

}  // namespace

TEST(LoopCandidates, FindsTheRevisitAndCorrectsTheDrift) {
  const Drive d = drive();
  reg::LoopProposalReport report;
  int loads = 0;
  const auto candidates = reg::proposeLoopCandidates(
      d.scans, [&](std::size_t i) { ++loads; return d.clouds[i]; }, {}, options(), &report);
  EXPECT_EQ(report.proposed, candidates.size());
  EXPECT_LE(loads, 5);  // each scan read once however many pairs use it (submaps included)
  // 10/11 -> 13/14 is one revisit: one loop for it, the other tries suppressed or outranked.
  EXPECT_EQ(candidates.size(), 1u);
  EXPECT_GE(report.suppressed + report.same_revisit, 1u);
  ASSERT_FALSE(candidates.empty()) << "pairs in radius " << report.pairs_in_radius << ", low overlap "
                                   << report.low_overlap << ", failed " << report.registration_failed << ", gate "
                                   << report.below_gate;
  for (const auto& c : candidates) {
    const std::size_t from = static_cast<std::size_t>(c.from - 10), to = static_cast<std::size_t>(c.to - 10);
    EXPECT_LT(from, to);
    EXPECT_GE(d.scans[to].time - d.scans[from].time, 10.0);  // never the neighbours in time
    const Pose3 truth = d.truth[from].inverse() * d.truth[to];
    EXPECT_LT(mt::translationError(c.T_from_to, truth), 0.02) << c.from << "->" << c.to;
    EXPECT_LT(mt::rotationErrorDeg(c.T_from_to, truth), 0.2) << c.from << "->" << c.to;
    EXPECT_GE(c.fitness, options().min_fitness);
    EXPECT_GT(c.correction_m, 0.05);  // the drift was taken out
    EXPECT_EQ(c.method, "plane-icp");
    EXPECT_EQ(c.source, "radius");
    EXPECT_GT(c.information.trace(), 0.0);
    EXPECT_GT(c.score, 0.5);
    EXPECT_LE(c.score, c.fitness);
    EXPECT_EQ(c.submap_scans, 2u);  // the scans at 5 and 6 s
  }
}

TEST(LoopCandidates, KnownPairsAreNotProposedAgain) {
  const Drive d = drive();
  const auto first = reg::proposeLoopCandidates(d.scans, [&](std::size_t i) { return d.clouds[i]; }, {}, options());
  ASSERT_FALSE(first.empty());
  std::vector<reg::KnownLoop> known;
  for (const auto& c : first) known.push_back({c.to, c.from, false});  // either order
  reg::LoopProposalReport report;
  const auto again = reg::proposeLoopCandidates(d.scans, [&](std::size_t i) { return d.clouds[i]; }, known, options(), &report);
  EXPECT_TRUE(again.empty());
  EXPECT_GE(report.already_known, first.size());
  EXPECT_GE(report.near_known, 1u);  // the other pairs of that revisit
}

TEST(LoopCandidates, NearDuplicatesOfARejectedPairAreNeverProposed) {
  const Drive d = drive();
  // The operator rejected 10 -> 13 (5 s -> 45 s): 11 -> 14 (6 s -> 46 s) is the same revisit.
  reg::LoopProposalReport report;
  const auto c = reg::proposeLoopCandidates(d.scans, [&](std::size_t i) { return d.clouds[i]; }, {{10, 13, true}},
                                            options(), &report);
  EXPECT_TRUE(c.empty());
  EXPECT_EQ(report.already_known, 1u);
  EXPECT_GE(report.near_rejected, 1u);
  EXPECT_EQ(report.registered, 0u);  // not even registered
  // A rejected loop elsewhere (5 s -> 25 s is no revisit of 45 s) does not hide it.
  const auto other = reg::proposeLoopCandidates(d.scans, [&](std::size_t i) { return d.clouds[i]; }, {{10, 12, true}}, options());
  EXPECT_EQ(other.size(), 1u);
}

TEST(LoopCandidates, TheCapCountsTheSessionsLoops) {
  const Drive d = drive();
  reg::LoopCandidateOptions o = options();
  o.max_loops = 1;
  // One accepted/proposed loop elsewhere fills the cap...
  reg::LoopProposalReport report;
  EXPECT_TRUE(reg::proposeLoopCandidates(d.scans, [&](std::size_t i) { return d.clouds[i]; }, {{10, 12, false}}, o, &report)
                  .empty());
  EXPECT_EQ(report.over_cap, 1u);
  // ... a rejected one does not count.
  EXPECT_EQ(reg::proposeLoopCandidates(d.scans, [&](std::size_t i) { return d.clouds[i]; }, {{10, 12, true}}, o).size(), 1u);
  o.max_loops = 0;
  EXPECT_TRUE(reg::proposeLoopCandidates(d.scans, [&](std::size_t i) { return d.clouds[i]; }, {}, o).empty());
}

TEST(LoopCandidates, GuessedPairsBeyondTheRadiusGoTheSameWay) {
  Drive d = drive();
  // The late scans' estimates are 20 m off: no radius pair, but a place-recognition match with
  // a rough guess (0.5 m, 3 deg from the truth) is registered, gated and ranked like one.
  for (std::size_t i = 3; i < 5; ++i) d.scans[i].pose.translation() += Eigen::Vector3d(20.0, 0.0, 0.0);
  reg::LoopProposalReport report;
  EXPECT_TRUE(reg::proposeLoopCandidates(d.scans, [&](std::size_t i) { return d.clouds[i]; }, {}, options(), &report).empty());
  EXPECT_EQ(report.pairs_in_radius, 0u);
  const Pose3 truth = d.truth[0].inverse() * d.truth[4];
  std::vector<reg::GuessedPair> guessed{{0, 4, Pose3(truth * mt::randomPose(3.0, 0.5, 9)), "scan-context"},
                                        {1, 4, Pose3(d.truth[1].inverse() * d.truth[4]), "scan-context"}};
  const auto c = reg::proposeLoopCandidates(d.scans, [&](std::size_t i) { return d.clouds[i]; }, {}, options(), &report, {}, guessed);
  EXPECT_EQ(report.guessed_pairs, 2u);
  ASSERT_EQ(c.size(), 1u);  // one revisit
  EXPECT_EQ(c[0].source, "scan-context");
  EXPECT_EQ(c[0].to, 14);
  const Pose3 t = d.truth[static_cast<std::size_t>(c[0].from - 10)].inverse() * d.truth[4];
  EXPECT_LT(mt::translationError(c[0].T_from_to, t), 0.02);
  EXPECT_LT(mt::rotationErrorDeg(c[0].T_from_to, t), 0.2);
  // Bad indices are refused.
  EXPECT_THROW(reg::proposeLoopCandidates(d.scans, [&](std::size_t i) { return d.clouds[i]; }, {}, options(), nullptr, {},
                                          {{4, 0, Pose3::Identity(), "x"}}),
               std::invalid_argument);
}

TEST(LoopCandidates, NothingWithinTheTimeGapOrOutsideTheRadius) {
  Drive d = drive();
  reg::LoopCandidateOptions o = options();
  o.min_time_separation = 100.0;  // longer than the drive
  reg::LoopProposalReport report;
  EXPECT_TRUE(reg::proposeLoopCandidates(d.scans, [&](std::size_t i) { return d.clouds[i]; }, {}, o, &report).empty());
  EXPECT_EQ(report.pairs_in_radius, 0u);
  // Far apart in time but not in driven path (a slow walker): no loop.
  o = options();
  o.min_path_separation = 1000.0;
  EXPECT_TRUE(reg::proposeLoopCandidates(d.scans, [&](std::size_t i) { return d.clouds[i]; }, {}, o, &report).empty());
  EXPECT_EQ(report.pairs_in_radius, 0u);
  // Unknown times: the sequence gap decides (indices 0 and 4 are 4 apart).
  for (auto& s : d.scans) s.time = NAN;
  o = options();
  o.min_sequence_separation = 5;
  EXPECT_TRUE(reg::proposeLoopCandidates(d.scans, [&](std::size_t i) { return d.clouds[i]; }, {}, o).empty());
  o.min_sequence_separation = 1;
  o.search_radius = 1e-3;
  EXPECT_TRUE(reg::proposeLoopCandidates(d.scans, [&](std::size_t i) { return d.clouds[i]; }, {}, o).empty());
}

TEST(LoopCandidates, InvalidOptionsThrowNamingTheField) {
  reg::LoopCandidateOptions o;
  o.min_fitness = 2.0;
  try {
    reg::proposeLoopCandidates({}, [](std::size_t) { return std::vector<Eigen::Vector3d>{}; }, {}, o);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("min_fitness"), std::string::npos);
  }
}

// The proposal reports through core/common's Progress: fractions in [0, 1] that never go back,
// ending at 1, with the same text throughout; a cancel throws common::Cancelled.
TEST(LoopCandidates, ReportsProgressAndCanBeCancelled) {
  const Drive d = drive();
  struct Recording : mapstation::common::Progress {
    void report(double fraction, const std::string& text) override {
      fractions.push_back(fraction);
      EXPECT_EQ(text, "registering loop candidates");
      if (cancel_after > 0 && fractions.size() >= cancel_after) stop = true;
    }
    bool cancelled() const override { return stop; }
    std::vector<double> fractions;
    std::size_t cancel_after = 0;
    bool stop = false;
  } progress;
  const auto candidates =
      reg::proposeLoopCandidates(d.scans, [&](std::size_t i) { return d.clouds[i]; }, {}, options(), nullptr, &progress);
  EXPECT_EQ(candidates.size(), 1u);
  ASSERT_GE(progress.fractions.size(), 2u);
  for (std::size_t k = 1; k < progress.fractions.size(); ++k) EXPECT_GE(progress.fractions[k], progress.fractions[k - 1]);
  EXPECT_GE(progress.fractions.front(), 0.0);
  EXPECT_EQ(progress.fractions.back(), 1.0);

  Recording cancelling;
  cancelling.cancel_after = 1;
  EXPECT_THROW(reg::proposeLoopCandidates(d.scans, [&](std::size_t i) { return d.clouds[i]; }, {}, options(), nullptr,
                                          &cancelling),
               mapstation::common::Cancelled);
  EXPECT_EQ(cancelling.fractions.size(), 1u);
}
