// Scan Context descriptor: a yaw of the sensor shifts the columns and comes back from the
// comparison; a small translation keeps the distance small, another place makes it large;
// invalid options are refused; empty, degenerate and narrow clouds give clear results.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include "garage_scan.hpp"
#include "mapstation/registration/scan_context.hpp"

namespace reg = mapstation::registration;
namespace mt = mapstation::test;
using mapstation::geometry::Pose3;

namespace {

constexpr double kPi = 3.14159265358979323846;

Eigen::Matrix3d rz(double yaw) { return Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix(); }

std::vector<Eigen::Vector3d> rotated(const Eigen::Matrix3d& R, const std::vector<Eigen::Vector3d>& points) {
  std::vector<Eigen::Vector3d> out;
  for (const auto& p : points) out.push_back(R * p);
  return out;
}

double angleDiff(double a, double b) { return std::abs(std::remainder(a - b, 2.0 * kPi)); }

// Random "structure": a point at the centre of every third bin, random heights (exact bins).
std::vector<Eigen::Vector3d> binCentreCloud(const reg::ScanContextOptions& o, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> height(-0.5, 6.0);
  std::vector<Eigen::Vector3d> points;
  for (std::size_t r = 0; r < o.rings; ++r) {
    for (std::size_t s = 0; s < o.sectors; ++s) {
      if ((r * 7 + s * 3 + seed) % 3 != 0) continue;
      const double range = (static_cast<double>(r) + 0.5) * o.max_radius / static_cast<double>(o.rings);
      const double azimuth = -kPi + (static_cast<double>(s) + 0.5) * 2.0 * kPi / static_cast<double>(o.sectors);
      if (range < o.min_radius) continue;
      points.emplace_back(range * std::cos(azimuth), range * std::sin(azimuth), height(rng));
    }
  }
  return points;
}

// The garage scan from the drive at time t (a 360 deg sensor), every 4th ray.
std::vector<Eigen::Vector3d> garage(double t) { return mt::garageScan(mt::garageSensorPose(t), 0.01, 7, 4); }

}  // namespace

TEST(ScanContext, YawShiftsTheColumnsExactly) {
  reg::ScanContextOptions o;
  o.sensor_height = 2.0;  // a fixed floor, so the heights do not depend on the cloud
  const auto cloud = binCentreCloud(o, 1);
  const auto a = reg::makeScanContext(cloud, o);
  ASSERT_FALSE(a.empty());
  for (int k : {1, 7, 30, 59}) {
    // b's sensor is turned by k sectors: p_a = Rz(yaw) p_b.
    const double yaw = k * 2.0 * kPi / static_cast<double>(o.sectors);
    const auto b = reg::makeScanContext(rotated(rz(-yaw), cloud), o);
    for (Eigen::Index s = 0; s < b.bins.cols(); ++s) {
      const Eigen::Index sa = (s + k) % static_cast<Eigen::Index>(o.sectors);
      EXPECT_TRUE(b.bins.col(s).isApprox(a.bins.col(sa))) << "k " << k << " column " << s;
    }
    EXPECT_TRUE(b.ring_key.isApprox(a.ring_key));
    const auto m = reg::compareScanContexts(a, b, o);
    ASSERT_TRUE(m.valid());
    EXPECT_EQ(m.shift, static_cast<std::size_t>(k));
    EXPECT_NEAR(m.distance, 0.0, 1e-12);
    EXPECT_LT(angleDiff(m.yaw, yaw), 1e-9) << "k " << k;
  }
}

TEST(ScanContext, YawOfARealisticScanWithinOneSector) {
  reg::ScanContextOptions o;
  const auto cloud = garage(5.0);
  const auto a = reg::makeScanContext(cloud, o);
  ASSERT_GT(a.occupied_columns, 50u);
  const double sector = 2.0 * kPi / static_cast<double>(o.sectors);
  for (double deg : {0.0, 13.0, 95.0, -120.0, 179.0}) {
    const double yaw = deg * kPi / 180.0;
    const auto b = reg::makeScanContext(rotated(rz(-yaw), cloud), o);
    EXPECT_LT(reg::ringKeyDistance(a, b), 0.03 * a.ring_key.norm()) << deg;  // binning changes a little
    const auto m = reg::compareScanContexts(a, b, o);
    EXPECT_LT(m.distance, 0.1) << deg;
    EXPECT_LT(angleDiff(m.yaw, yaw), sector) << deg << " deg, got " << m.yaw * 180.0 / kPi;
  }
}

TEST(ScanContext, SmallTranslationSmallDistanceOtherPlaceLarge) {
  reg::ScanContextOptions o;
  const auto a = reg::makeScanContext(garage(5.0), o);
  // Half a metre along the drive: the same place.
  const Pose3 T0 = mt::garageSensorPose(5.0);
  double t1 = 5.0;
  while ((mt::garageSensorPose(t1).translation() - T0.translation()).norm() < 0.5) t1 += 0.05;
  const auto near = reg::compareScanContexts(a, reg::makeScanContext(garage(t1), o), o);
  // A synthetic scene unlike the garage.
  const auto other = reg::compareScanContexts(a, reg::makeScanContext(binCentreCloud(o, 3), o), o);
  EXPECT_LT(near.distance, 0.15);
  EXPECT_GT(other.distance, 0.3);
  EXPECT_GT(other.distance, 2.0 * near.distance);
}

TEST(ScanContext, ValidateRefusesBadOptions) {
  EXPECT_EQ(reg::ScanContextOptions{}.validate(), "");
  auto refuses = [](auto change, const char* field) {
    reg::ScanContextOptions o;
    change(o);
    const std::string e = o.validate();
    EXPECT_NE(e.find(field), std::string::npos) << e;
    EXPECT_THROW(reg::makeScanContext({Eigen::Vector3d(1, 0, 0)}, o), std::invalid_argument);
  };
  refuses([](auto& o) { o.rings = 0; }, "rings");
  refuses([](auto& o) { o.sectors = 2; }, "sectors");
  refuses([](auto& o) { o.max_radius = -1; }, "max_radius");
  refuses([](auto& o) { o.max_radius = std::numeric_limits<double>::quiet_NaN(); }, "max_radius");
  refuses([](auto& o) { o.min_radius = 50; }, "min_radius");
  refuses([](auto& o) { o.sensor_height = -1; }, "sensor_height");
  refuses([](auto& o) { o.floor_quantile = 1.0; }, "floor_quantile");
  refuses([](auto& o) { o.max_height = 0; }, "max_height");
  refuses([](auto& o) { o.min_common_columns = 0; }, "min_common_columns");
  refuses([](auto& o) { o.min_common_columns = 61; }, "min_common_columns");
}

TEST(ScanContext, EmptyAndDegenerateClouds) {
  reg::ScanContextOptions o;
  const auto empty = reg::makeScanContext({}, o);
  EXPECT_TRUE(empty.empty());
  EXPECT_EQ(empty.bins.rows(), 20);
  EXPECT_EQ(empty.bins.cols(), 60);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  // Non-finite points, points at the sensor and beyond the range only: still empty.
  const auto junk = reg::makeScanContext(
      {Eigen::Vector3d(nan, 1, 1), Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(500, 0, 0),
       Eigen::Vector3d(1, std::numeric_limits<double>::infinity(), 0)},
      o);
  EXPECT_TRUE(junk.empty());
  EXPECT_EQ(junk.points_used, 0u);
  const auto full = reg::makeScanContext(garage(5.0), o);
  for (const auto* e : {&empty, &junk}) {
    const auto m = reg::compareScanContexts(*e, full, o);
    EXPECT_FALSE(m.valid());
    EXPECT_EQ(m.distance, 1.0);
  }
  // One point: one occupied column, fewer than min_common_columns: not comparable.
  const auto single = reg::makeScanContext({Eigen::Vector3d(5, 0, 1)}, o);
  EXPECT_EQ(single.occupied_columns, 1u);
  EXPECT_FALSE(reg::compareScanContexts(single, single, o).valid());
  // A flat floor (all heights equal): comparable with itself at distance 0.
  std::vector<Eigen::Vector3d> floor;
  for (int i = 0; i < 400; ++i) floor.emplace_back(2.0 + 0.1 * i * std::cos(i), 0.1 * i * std::sin(i), -1.0);
  const auto flat = reg::makeScanContext(floor, o);
  EXPECT_NEAR(reg::compareScanContexts(flat, flat, o).distance, 0.0, 1e-12);
  // Different sizes are not comparable.
  reg::ScanContextOptions other = o;
  other.sectors = 30;
  EXPECT_FALSE(reg::compareScanContexts(full, reg::makeScanContext(garage(5.0), other), o).valid());
}

TEST(ScanContext, NarrowFieldOfViewComparesOnlyTheOccupiedColumns) {
  reg::ScanContextOptions o;
  // A 70 deg forward wedge of the garage scan, and the same wedge seen with the sensor turned 20 deg.
  auto wedge = [](const std::vector<Eigen::Vector3d>& points) {
    std::vector<Eigen::Vector3d> out;
    for (const auto& p : points) {
      if (std::abs(std::atan2(p.y(), p.x())) < 35.0 * kPi / 180.0) out.push_back(p);
    }
    return out;
  };
  const auto cloud = garage(5.0);
  const double yaw = 20.0 * kPi / 180.0;
  const auto a = reg::makeScanContext(wedge(cloud), o);
  const auto b = reg::makeScanContext(wedge(rotated(rz(-yaw), cloud)), o);
  EXPECT_LE(a.occupied_columns, 13u);
  const auto m = reg::compareScanContexts(a, b, o);
  ASSERT_TRUE(m.valid());
  EXPECT_LT(m.distance, 0.1);
  EXPECT_LT(angleDiff(m.yaw, yaw), 2.0 * kPi / 60.0);
  EXPECT_GE(m.common_columns, 5u);
}
