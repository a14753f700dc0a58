// Place recognition on simulated garage scans: the revisit of the figure-eight drive is found even
// with the late poses 30 m and 90 deg off, its guess registered to the truth; the time separation,
// cancellation, option checks, loading once and determinism.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "garage_scan.hpp"
#include "mapstation/registration/place_recognition.hpp"

namespace reg = mapstation::registration;
namespace mt = mapstation::test;
using mapstation::geometry::Pose3;

namespace {

using Drive = mt::GarageRevisitDrive;

// The estimates of the late scans are far off (30 m, 90 deg about z, 0.5 m up).
Drive drive() {
  Pose3 offset = Pose3::Identity();
  offset.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  offset.translation() = Eigen::Vector3d(30.0, -10.0, 0.5);
  return mt::garageRevisitDrive([&](const Pose3& truth) { return Pose3(offset * truth); }, 4);
}

reg::PlaceRecognitionOptions options() {
  reg::PlaceRecognitionOptions o;
  o.min_time_separation = 10.0;
  return o;
}

}  // namespace

TEST(PlaceRecognition, FindsTheRevisitWhateverThePosePositions) {
  const Drive d = drive();
  reg::PlaceRecognitionReport report;
  int loads = 0;
  const auto matches = reg::recognizePlaces(d.scans, [&](std::size_t i) { ++loads; return d.clouds[i]; }, options(),
                                            &report);
  EXPECT_EQ(loads, 5);
  EXPECT_EQ(report.scans, 5u);
  EXPECT_EQ(report.matches, matches.size());
  EXPECT_FALSE(report.summary().empty());
  ASSERT_FALSE(matches.empty()) << report.summary();
  bool found = false;
  for (const auto& m : matches) {
    EXPECT_LT(m.earlier, m.later);
    EXPECT_EQ(m.earlier_id, d.scans[m.earlier].id);
    EXPECT_EQ(m.later_id, d.scans[m.later].id);
    EXPECT_GE(d.scans[m.later].time - d.scans[m.earlier].time, 10.0);  // never neighbours in time
    EXPECT_LE(m.distance, options().max_distance);
    // The garage is nearly symmetric: a match may come out turned by 180 deg (with a high fitness,
    // see the limitations in place_recognition.hpp), so only the revisit itself is asserted.
    const Pose3 truth = d.truth[m.earlier].inverse() * d.truth[m.later];
    if (truth.translation().norm() < 3.0 && mt::translationError(m.T_from_to_guess, truth) < 0.3 &&
        mt::rotationErrorDeg(m.T_from_to_guess, truth) < 1.0) {
      found = true;
      EXPECT_GE(m.fitness, options().min_fitness);
    }
  }
  EXPECT_TRUE(found);
}

TEST(PlaceRecognition, DescriptorGuessWithoutRegistration) {
  const Drive d = drive();
  auto o = options();
  o.verify_registration = false;
  const auto matches = reg::recognizePlaces(d.scans, [&](std::size_t i) { return d.clouds[i]; }, o);
  bool found = false;
  for (const auto& m : matches) {
    EXPECT_EQ(m.fitness, 0.0);
    EXPECT_NEAR(m.T_from_to_guess.translation().z(), 0.0, 0.05);  // near-level poses: a horizontal offset
    const Pose3 truth = d.truth[m.earlier].inverse() * d.truth[m.later];
    if (m.later == 4 && m.earlier == 0) {
      found = true;
      EXPECT_LT(mt::rotationErrorDeg(m.T_from_to_guess, truth), 6.0) << "within one sector";
      EXPECT_LT(mt::translationError(m.T_from_to_guess, truth), 1.0) << "the bird's-eye offset";
    }
  }
  EXPECT_TRUE(found);
}

TEST(PlaceRecognition, TimeSeparationAndMaxMatches) {
  const Drive d = drive();
  auto o = options();
  o.min_time_separation = 1000.0;  // nothing is far enough apart
  EXPECT_TRUE(reg::recognizePlaces(d.scans, [&](std::size_t i) { return d.clouds[i]; }, o).empty());
  // Unknown times: the sequence gap decides (3 is needed; only 0->3, 0->4, 1->4 qualify).
  auto untimed = d.scans;
  for (auto& s : untimed) s.time = std::nan("");
  o.min_sequence_separation = 3;
  o.max_distance = 1.0;
  o.max_matches_per_scan = 5;
  const auto m = reg::recognizePlaces(untimed, [&](std::size_t i) { return d.clouds[i]; }, o);
  for (const auto& x : m) EXPECT_GE(x.later - x.earlier, 3u);
  EXPECT_LE(m.size(), 3u);
}

TEST(PlaceRecognition, ProgressMayCancel) {
  const Drive d = drive();
  // Asks to stop once past half-way: the next scan's check throws.
  struct CancelPastHalf : mapstation::common::Progress {
    void report(double f, const std::string& text) override {
      ++calls;
      EXPECT_GT(f, 0.0);
      EXPECT_LE(f, 1.0);
      EXPECT_EQ(text, "recognizing places");
      if (f > 0.5) stop = true;
    }
    bool cancelled() const override { return stop; }
    int calls = 0;
    bool stop = false;
  } progress;
  EXPECT_THROW(reg::recognizePlaces(d.scans, [&](std::size_t i) { return d.clouds[i]; }, options(), nullptr, &progress),
               mapstation::common::Cancelled);
  EXPECT_EQ(progress.calls, 3);
}

TEST(PlaceRecognition, ValidateRefusesBadOptions) {
  EXPECT_EQ(reg::PlaceRecognitionOptions{}.validate(), "");
  auto refuses = [](auto change, const char* field) {
    reg::PlaceRecognitionOptions o;
    change(o);
    const std::string e = o.validate();
    EXPECT_NE(e.find(field), std::string::npos) << e;
    EXPECT_THROW(reg::recognizePlaces({}, [](std::size_t) { return std::vector<Eigen::Vector3d>{}; }, o),
                 std::invalid_argument);
  };
  refuses([](auto& o) { o.descriptor.rings = 0; }, "descriptor.rings");
  refuses([](auto& o) { o.min_time_separation = -1; }, "min_time_separation");
  refuses([](auto& o) { o.min_sequence_separation = 0; }, "min_sequence_separation");
  refuses([](auto& o) { o.ring_key_candidates = 0; }, "ring_key_candidates");
  refuses([](auto& o) { o.max_distance = 0; }, "max_distance");
  refuses([](auto& o) { o.max_matches_per_scan = 0; }, "max_matches_per_scan");
  refuses([](auto& o) { o.accumulate_distance = -1; }, "accumulate_distance");
}

TEST(PlaceRecognition, EmptyScansAndDeterminism) {
  Drive d = drive();
  d.clouds[0].clear();  // an empty scan is described (empty) and never matched
  reg::PlaceRecognitionReport report;
  auto o = options();
  o.accumulate_scans = 2;  // accumulation with an empty neighbour must not break either
  const auto first = reg::recognizePlaces(d.scans, [&](std::size_t i) { return d.clouds[i]; }, o, &report);
  EXPECT_EQ(report.empty_descriptors, 1u);
  for (const auto& m : first) EXPECT_NE(m.earlier, 0u);
  const auto second = reg::recognizePlaces(d.scans, [&](std::size_t i) { return d.clouds[i]; }, o);
  ASSERT_EQ(first.size(), second.size());
  for (std::size_t k = 0; k < first.size(); ++k) {
    EXPECT_EQ(first[k].earlier, second[k].earlier);
    EXPECT_EQ(first[k].later, second[k].later);
    EXPECT_EQ(first[k].distance, second[k].distance);
    EXPECT_TRUE(first[k].T_from_to_guess.isApprox(second[k].T_from_to_guess));
  }
  EXPECT_TRUE(reg::recognizePlaces({}, [](std::size_t) { return std::vector<Eigen::Vector3d>{}; }, o).empty());
}

TEST(PlaceRecognition, LevellingRemovesOnlyTheHeading) {
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(-0.05, Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  const Eigen::Matrix3d L = reg::levellingRotation(R);
  // Same gravity direction as the pose: L's z row equals R's z row.
  EXPECT_TRUE(L.row(2).isApprox(R.row(2), 1e-12));
  // No heading left: the levelled x axis has no y component in the world's xy plane.
  EXPECT_NEAR((L.col(0))(1), 0.0, 1e-12);
  // The heading is the only difference.
  const Eigen::Matrix3d Rz = R * L.transpose();
  EXPECT_NEAR(Rz(2, 2), 1.0, 1e-12);
}
