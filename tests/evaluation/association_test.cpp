#include <gtest/gtest.h>

#include "mapstation/evaluation/association.hpp"
#include "mapstation/evaluation/evaluation_error.hpp"
#include "synthetic_trajectories.hpp"

using namespace mapstation;
using namespace mapstation::evaluation;

namespace {

geometry::Trajectory withStamps(const std::vector<double>& stamps) {
  geometry::Trajectory t;
  for (std::size_t i = 0; i < stamps.size(); ++i) {
    geometry::StampedPose p;
    p.t = stamps[i];
    p.pose.translation() = Eigen::Vector3d(static_cast<double>(i), 0.0, 0.0);
    t.push_back(p);
  }
  return t;
}

std::string messageOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const EvaluationError& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace

TEST(Association, ByTimestampKeepsNearestWithinLimit) {
  const auto reference = withStamps({0.0, 0.1, 0.2, 0.3, 0.4, 0.5});
  // 0.105 is 5 ms from 0.1; 0.23 is 30 ms from 0.2 (rejected at 10 ms); 0.4995 matches 0.5.
  const auto estimate = withStamps({0.003, 0.105, 0.23, 0.4995});
  const Association a = associate(reference, estimate);
  ASSERT_EQ(a.size(), 3u);
  EXPECT_EQ(a.reference_indices, (std::vector<std::size_t>{0, 1, 5}));
  EXPECT_EQ(a.estimate_indices, (std::vector<std::size_t>{0, 1, 3}));
  EXPECT_NEAR(a.max_time_difference_s, 0.005, 1e-12);
  EXPECT_EQ(a.reference[2].t, 0.5);
  EXPECT_EQ(a.estimate[2].t, 0.4995);
  EXPECT_EQ(a.reference_input_size, 6u);
  EXPECT_EQ(a.estimate_input_size, 4u);

  AssociationOptions wide;
  wide.max_time_difference_s = 0.05;
  EXPECT_EQ(associate(reference, estimate, wide).size(), 4u);
}

TEST(Association, EstimateOffsetShiftsItsClock) {
  const auto reference = withStamps({10.0, 10.1, 10.2});
  const auto estimate = withStamps({0.0, 0.1, 0.2});
  EXPECT_THROW(associate(reference, estimate), EvaluationError);
  AssociationOptions options;
  options.estimate_time_offset_s = 10.0;
  const Association a = associate(reference, estimate, options);
  EXPECT_EQ(a.size(), 3u);
  EXPECT_EQ(a.reference_indices, (std::vector<std::size_t>{0, 1, 2}));
}

TEST(Association, LongerEstimateIsLookedUpFromTheReference) {
  // The estimate is the longer one: each reference stamp picks its nearest estimate stamp.
  const auto reference = withStamps({0.0, 1.0});
  const auto estimate = withStamps({-0.004, 0.002, 0.5, 0.995, 1.008});
  const Association a = associate(reference, estimate);
  EXPECT_EQ(a.estimate_indices, (std::vector<std::size_t>{1, 3}));
  EXPECT_EQ(a.reference_indices, (std::vector<std::size_t>{0, 1}));
}

TEST(Association, RepeatedStampsResolveToTheEarliest) {
  const auto reference = withStamps({0.0, 0.1, 0.1, 0.1, 0.2});
  const Association a = associate(reference, withStamps({0.1, 0.15}));
  // 0.15 is 0.05 s from any reference stamp and stays unmatched.
  ASSERT_EQ(a.size(), 1u);
  EXPECT_EQ(a.reference_indices[0], 1u);
}

TEST(Association, ByIndexNeedsEqualCounts) {
  const auto reference = test::straightLine(10, 1.0);
  const auto estimate = test::straightLine(9, 1.0);
  AssociationOptions options;
  options.method = AssociationMethod::ByIndex;
  const std::string message = messageOf([&] { associate(reference, estimate, options); });
  EXPECT_NE(message.find("equal pose counts"), std::string::npos) << message;
  EXPECT_NE(message.find("10"), std::string::npos) << message;
  EXPECT_NE(message.find("9"), std::string::npos) << message;
  EXPECT_EQ(associate(reference, reference, options).size(), 10u);
}

TEST(Association, RejectsBadInputsClearly) {
  const auto good = withStamps({0.0, 0.1, 0.2});
  EXPECT_NE(messageOf([&] { associate(good, withStamps({5.0, 6.0})); }).find("no timestamps match"),
            std::string::npos);
  EXPECT_NE(messageOf([&] { associate(good, withStamps({0.0, 0.2, 0.1})); }).find("decrease at pose 2"),
            std::string::npos);
  EXPECT_NE(messageOf([&] { associate(good, withStamps({0.0, std::nan("")})); }).find("not finite"),
            std::string::npos);
  EXPECT_NE(messageOf([&] { associate(good, {}); }).find("empty"), std::string::npos);
  AssociationOptions bad;
  bad.max_time_difference_s = -1.0;
  EXPECT_FALSE(bad.validate().empty());
  EXPECT_THROW(associate(good, good, bad), EvaluationError);
}

TEST(Association, PoseValidityCheckNamesTheIndex) {
  auto t = test::straightLine(5, 1.0);
  EXPECT_NO_THROW(checkPosesValid(t, "estimate"));
  t[3].pose.translation().y() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(messageOf([&] { checkPosesValid(t, "estimate"); }).find("estimate: pose 3"), std::string::npos);
  t[3].pose.translation().y() = 0.0;
  t[2].pose.linear() *= 2.0;
  EXPECT_NE(messageOf([&] { checkPosesValid(t, "estimate"); }).find("not a rotation"), std::string::npos);
}
