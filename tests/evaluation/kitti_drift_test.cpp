#include <gtest/gtest.h>

#include <cmath>

#include "mapstation/evaluation/evaluation_error.hpp"
#include "mapstation/evaluation/kitti_drift.hpp"
#include "synthetic_trajectories.hpp"

using namespace mapstation;
using namespace mapstation::evaluation;

TEST(KittiDrift, ConstantScaleDriftGivesKnownTranslationError) {
  // 1 m steps over 1000 m; the estimate moves 1.02 m per step: every segment is 2 % too long.
  const auto reference = test::straightLine(1001, 1.0);
  const auto estimate = test::straightLine(1001, 1.02);
  const KittiDriftResult r = kittiDrift(reference, estimate);
  ASSERT_TRUE(r.available) << r.message;
  // A segment ends at the first frame *more* than L along, i.e. L + 1 steps: error 0.02 (L + 1) m.
  double expected_sum = 0.0;
  for (const KittiSegment& s : r.segments) {
    EXPECT_NEAR(s.translation_error, 0.02 * (s.length_m + 1.0) / s.length_m, 1e-12);
    expected_sum += 0.02 * (s.length_m + 1.0) / s.length_m;
  }
  EXPECT_NEAR(r.t_rel_pct, expected_sum / static_cast<double>(r.segments.size()) * 100.0, 1e-9);
  EXPECT_NEAR(r.t_rel_pct, 2.0, 0.02);
  EXPECT_NEAR(r.r_rel_deg_per_100m, 0.0, 1e-12);
  EXPECT_NEAR(r.reference_path_length_m, 1000.0, 1e-9);
  ASSERT_EQ(r.per_length.size(), 8u);
  // First frames 0, 10, ...; a length-L segment needs first + L + 1 <= 1000.
  EXPECT_EQ(r.per_length[0].length_m, 100.0);
  EXPECT_EQ(r.per_length[0].segments, 90u);  // first in 0..890
  EXPECT_EQ(r.per_length[7].segments, 20u);  // first in 0..190
  EXPECT_EQ(r.segments.front().first, 0u);
  EXPECT_EQ(r.segments.front().last, 101u);
  EXPECT_NEAR(r.per_length[0].t_rel_pct, 2.02, 1e-9);
  EXPECT_NEAR(r.per_length[7].t_rel_pct, 2.0025, 1e-9);
}

TEST(KittiDrift, ConstantHeadingDriftGivesKnownRotationError) {
  // The estimate's heading turns 0.001 rad per metre travelled while the reference goes straight:
  // over a segment of length L (L + 1 steps of 1 m) the error rotation is 0.001 (L + 1) rad.
  const auto reference = test::straightLine(1001, 1.0);
  geometry::Trajectory estimate = reference;
  const double rate = 0.001;
  for (std::size_t i = 0; i < estimate.size(); ++i) {
    estimate[i].pose.linear() =
        Eigen::AngleAxisd(rate * static_cast<double>(i), Eigen::Vector3d::UnitZ()).toRotationMatrix();
  }
  const KittiDriftResult r = kittiDrift(reference, estimate);
  ASSERT_TRUE(r.available);
  double expected_sum = 0.0;
  for (const KittiSegment& s : r.segments) {
    const double per_metre = rate * static_cast<double>(s.last - s.first) / s.length_m;
    EXPECT_NEAR(s.rotation_error_rad_per_m, per_metre, 1e-12);
    expected_sum += per_metre;
  }
  const double expected = expected_sum / static_cast<double>(r.segments.size()) * 180.0 / M_PI * 100.0;
  EXPECT_NEAR(r.r_rel_deg_per_100m, expected, 1e-9);
  EXPECT_NEAR(r.r_rel_deg_per_100m, rate * 180.0 / M_PI * 100.0, 0.01 * rate * 180.0 / M_PI * 100.0);
}

TEST(KittiDrift, ShortPathReportsAbsenceInsteadOfNumbers) {
  const auto reference = test::straightLine(60, 1.0);
  const KittiDriftResult r = kittiDrift(reference, reference);
  EXPECT_FALSE(r.available);
  EXPECT_NE(r.message.find("too short"), std::string::npos) << r.message;
  EXPECT_TRUE(r.segments.empty());
  // A custom shorter length makes it measurable again.
  KittiDriftOptions short_segments;
  short_segments.segment_lengths_m = {20.0};
  short_segments.first_frame_step = 1;
  const KittiDriftResult s = kittiDrift(reference, reference, short_segments);
  EXPECT_TRUE(s.available);
  EXPECT_EQ(s.segments.size(), 39u);  // last = first + 21 must exist (<= 59): first in 0..38
  EXPECT_NEAR(s.t_rel_pct, 0.0, 1e-12);
}

TEST(KittiDrift, RejectsMismatchedCountsAndBadOptions) {
  const auto reference = test::straightLine(200, 1.0);
  try {
    kittiDrift(reference, test::straightLine(199, 1.0));
    FAIL() << "no error for 200 vs 199 poses";
  } catch (const EvaluationError& e) {
    EXPECT_NE(std::string(e.what()).find("200 vs 199"), std::string::npos) << e.what();
  }
  KittiDriftOptions bad;
  bad.first_frame_step = 0;
  EXPECT_THROW(kittiDrift(reference, reference, bad), EvaluationError);
  bad = KittiDriftOptions{};
  bad.segment_lengths_m = {100.0, -5.0};
  EXPECT_FALSE(bad.validate().empty());
}
