// Place recognition on real Livox keyframes (hku_mb_keyframes, ~70 deg forward field of view):
// with the SC-PGO poses as the truth, the matches proposed from odometry poses whose second half
// is moved 5 m and turned 30 deg (so positions cannot help) are mostly true revisits, with a yaw
// guess a registration can start from. Prints the figures (matches, precision, recall, timings);
// MAPSTATION_PLACE_VERBOSE=1 lists every match.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "mapstation/io/point_cloud_io.hpp"
#include "mapstation/io/trajectory_io.hpp"
#include "mapstation/registration/place_recognition.hpp"
#include "test_data.hpp"

namespace reg = mapstation::registration;
namespace io = mapstation::io;
using mapstation::geometry::Pose3;

namespace {

constexpr double kRevisitTime = 30.0;    // s between the two scans
constexpr double kRevisitRadius = 3.0;   // m between their true positions
constexpr double kYawToleranceDeg = 20.0;

std::string scanName(std::size_t i) {
  char name[32];
  std::snprintf(name, sizeof name, "%06zu.pcd", i);
  return name;
}

}  // namespace

TEST(PlaceRecognitionRealData, HkuMainBuildingRevisitsFromOffsetOdometry) {
  MAPSTATION_SHARED_DATA_OR_SKIP(dir, "lidar/hku_mb_keyframes");
  auto odom = io::readTrajectory(dir / "odom_poses.txt", io::TrajectoryFormat::Kitti);
  const auto truth = io::readTrajectory(dir / "optimized_poses.txt", io::TrajectoryFormat::Kitti);
  io::applyTimestamps(odom, dir / "times.txt");
  ASSERT_EQ(odom.size(), truth.size());
  const std::size_t n = odom.size();

  // Odometry with its second half 5 m and 30 deg away: a drift no radius search would bridge.
  Pose3 offset = Pose3::Identity();
  offset.linear() = Eigen::AngleAxisd(30.0 * M_PI / 180.0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  offset.translation() = Eigen::Vector3d(5.0, -3.0, 0.0);
  offset.translation() *= 5.0 / offset.translation().norm();
  std::vector<reg::LoopScan> scans(n);
  for (std::size_t i = 0; i < n; ++i) {
    scans[i].id = static_cast<std::int64_t>(i);
    scans[i].time = odom[i].t;
    scans[i].pose = i >= n / 2 ? Pose3(offset * odom[i].pose) : odom[i].pose;
  }

  reg::PlaceRecognitionOptions o;
  o.min_time_separation = kRevisitTime;
  reg::PlaceRecognitionReport report;
  const auto t0 = std::chrono::steady_clock::now();
  const auto matches = reg::recognizePlaces(
      scans, [&](std::size_t i) { return io::readPointCloud(dir / "Scans" / scanName(i)).points; }, o, &report);
  const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  // The true revisits, and the later scans that have one.
  std::size_t revisits = 0;
  std::vector<bool> has_revisit(n, false);
  for (std::size_t j = 0; j < n; ++j) {
    for (std::size_t i = j + 1; i < n; ++i) {
      if (odom[i].t - odom[j].t < kRevisitTime) continue;
      if ((truth[i].pose.translation() - truth[j].pose.translation()).norm() < kRevisitRadius) {
        ++revisits;
        has_revisit[i] = true;
      }
    }
  }
  std::size_t scans_with_revisit = 0;
  for (bool b : has_revisit) scans_with_revisit += b ? 1 : 0;

  // A match is correct when its guess lies within 3 m / 20 deg of the true relative pose; it is a
  // true revisit when, besides, the two scans lie within 3 m of each other.
  std::size_t correct = 0, revisit_matches = 0;
  std::vector<bool> recalled(n, false);
  double worst_t = 0.0, worst_deg = 0.0;
  for (const auto& m : matches) {
    EXPECT_GE(odom[m.later].t - odom[m.earlier].t, kRevisitTime);
    const Pose3 T = truth[m.earlier].pose.inverse() * truth[m.later].pose;
    const double apart = T.translation().norm();
    const double t_error = (m.T_from_to_guess.translation() - T.translation()).norm();
    const double deg_error = Eigen::AngleAxisd(m.T_from_to_guess.linear().transpose() * T.linear()).angle() * 180 / M_PI;
    const bool ok = t_error < kRevisitRadius && deg_error < kYawToleranceDeg;
    if (ok) {
      ++correct;
      worst_t = std::max(worst_t, t_error);
      worst_deg = std::max(worst_deg, deg_error);
      if (apart < kRevisitRadius) {
        ++revisit_matches;
        recalled[m.later] = true;
      }
    }
    if (std::getenv("MAPSTATION_PLACE_VERBOSE")) {
      std::printf("  %3zu -> %3zu  d %.3f  cols %2zu  overlap %.2f  fitness %.2f  yaw %7.1f  apart %6.2f m  "
                  "guess error %5.2f m %5.1f deg %s\n",
                  m.earlier, m.later, m.distance, m.common_columns, m.overlap, m.fitness, m.yaw * 180 / M_PI, apart,
                  t_error, deg_error, ok ? "" : "WRONG");
    }
  }
  std::size_t scans_recalled = 0;
  for (bool b : recalled) scans_recalled += b ? 1 : 0;
  const double precision = matches.empty() ? 0.0 : static_cast<double>(correct) / static_cast<double>(matches.size());
  std::printf("hku_mb_keyframes: %zu scans, %zu true revisit pairs (> %.0f s, < %.0f m) over %zu later scans\n", n,
              revisits, kRevisitTime, kRevisitRadius, scans_with_revisit);
  std::printf("  options: accumulate %zu scans / %.1f m, max_distance %.2f, max_radius %.0f m, %zux%zu\n",
              o.accumulate_scans, o.accumulate_distance, o.max_distance, o.descriptor.max_radius, o.descriptor.rings,
              o.descriptor.sectors);
  std::printf("  matches %zu, correct %zu (precision %.1f %%; worst guess error of the correct %.2f m, %.1f deg), "
              "%zu of them between scans < %.0f m apart\n",
              matches.size(), correct, 100.0 * precision, worst_t, worst_deg, revisit_matches, kRevisitRadius);
  std::printf("  recall: %zu of %zu later scans with a revisit got a correct match (%.1f %%)\n", scans_recalled,
              scans_with_revisit, scans_with_revisit ? 100.0 * scans_recalled / scans_with_revisit : 0.0);
  std::printf("  %s; %.2f ms/scan describe+query, %.2f s total\n", report.summary().c_str(),
              1000.0 * (report.describe_seconds + report.query_seconds) / static_cast<double>(n), total);

  EXPECT_GE(revisit_matches, 5u);
  EXPECT_GE(precision, 0.8);
}
