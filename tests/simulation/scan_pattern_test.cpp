// LiDAR patterns: point rates, fields of view, time stamps and (for Livox) non-repetition.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "mapstation/simulation/scan_pattern.hpp"

namespace ms = mapstation::simulation;

namespace {

constexpr double kRadToDeg = 180.0 / M_PI;

double azimuthDeg(const Eigen::Vector3d& d) { return std::atan2(d.y(), d.x()) * kRadToDeg; }
double elevationDeg(const Eigen::Vector3d& d) { return std::asin(std::clamp(d.z(), -1.0, 1.0)) * kRadToDeg; }

// Occupied 0.2 x 0.2 degree cells of (azimuth, elevation) over `frames` consecutive frames.
std::size_t coveredCells(const ms::LidarSpec& spec, int frames) {
  std::set<std::pair<int, int>> cells;
  std::vector<ms::LidarRay> rays;
  for (int f = 0; f < frames; ++f) {
    ms::frameRays(spec, f * spec.frame_period, rays);
    for (const auto& r : rays) {
      cells.insert({static_cast<int>(std::floor(5.0 * azimuthDeg(r.direction))),
                    static_cast<int>(std::floor(5.0 * elevationDeg(r.direction)))});
    }
  }
  return cells.size();
}

void expectTimesInFrameAndSorted(const ms::LidarSpec& spec, const std::vector<ms::LidarRay>& rays) {
  ASSERT_FALSE(rays.empty());
  EXPECT_EQ(rays.front().time_offset, 0.0);
  EXPECT_LT(rays.back().time_offset, spec.frame_period);
  for (std::size_t i = 1; i < rays.size(); ++i) ASSERT_GE(rays[i].time_offset, rays[i - 1].time_offset);
  for (const auto& r : rays) ASSERT_NEAR(r.direction.norm(), 1.0, 1e-12);
}

}  // namespace

TEST(ScanPattern, ModelNamesRoundTrip) {
  for (auto model : {ms::LidarModel::Avia, ms::LidarModel::Mid360, ms::LidarModel::Spinning32}) {
    EXPECT_EQ(ms::lidarModelFromName(ms::lidarModelName(model)), model);
  }
  EXPECT_FALSE(ms::lidarModelFromName("velodyne"));
}

TEST(ScanPattern, AviaRosetteRateAndFieldOfView) {
  const ms::LidarSpec spec = ms::lidarSpec(ms::LidarModel::Avia);
  std::vector<ms::LidarRay> rays;
  ms::frameRays(spec, 3.0, rays);
  EXPECT_EQ(rays.size(), 24000u);  // 240k points/s at 10 Hz
  EXPECT_DOUBLE_EQ(static_cast<double>(rays.size()) / spec.frame_period, 240000.0);
  expectTimesInFrameAndSorted(spec, rays);
  double max_az = 0, max_el = 0;
  for (const auto& r : rays) {
    EXPECT_GT(r.direction.x(), 0.0);  // forward-looking
    max_az = std::max(max_az, std::abs(azimuthDeg(r.direction)));
    max_el = std::max(max_el, std::abs(elevationDeg(r.direction)));
  }
  // 70.4 x 77.2 deg: filled up to (nearly) the edges, never beyond.
  EXPECT_LE(max_az, 35.2 + 1e-9);
  EXPECT_GT(max_az, 34.5);
  EXPECT_LE(max_el, 38.6 + 1e-9);
  EXPECT_GT(max_el, 37.8);
}

TEST(ScanPattern, LivoxPatternsDoNotRepeat) {
  for (auto model : {ms::LidarModel::Avia, ms::LidarModel::Mid360}) {
    const ms::LidarSpec spec = ms::lidarSpec(model);
    std::vector<ms::LidarRay> first, second;
    ms::frameRays(spec, 0.0, first);
    ms::frameRays(spec, spec.frame_period, second);
    std::size_t same = 0;
    for (std::size_t i = 0; i < first.size(); ++i) same += (first[i].direction - second[i].direction).norm() < 1e-3;
    EXPECT_LT(same, first.size() / 20) << ms::lidarModelName(model);
    // Integrating 1 s covers clearly more of the field of view than one frame.
    EXPECT_GT(static_cast<double>(coveredCells(spec, 10)), 1.3 * static_cast<double>(coveredCells(spec, 1)))
        << ms::lidarModelName(model);
  }
}

TEST(ScanPattern, Mid360CoversAllAroundBetweenMinus7And52Degrees) {
  const ms::LidarSpec spec = ms::lidarSpec(ms::LidarModel::Mid360);
  std::vector<ms::LidarRay> rays;
  ms::frameRays(spec, 1.0, rays);
  EXPECT_EQ(rays.size(), 20000u);  // 200k points/s
  expectTimesInFrameAndSorted(spec, rays);
  std::set<int> sectors;
  double min_el = 90, max_el = -90;
  for (const auto& r : rays) {
    sectors.insert(static_cast<int>(std::floor((azimuthDeg(r.direction) + 180.0) / 10.0)) % 36);
    min_el = std::min(min_el, elevationDeg(r.direction));
    max_el = std::max(max_el, elevationDeg(r.direction));
  }
  EXPECT_EQ(sectors.size(), 36u);  // every 10 deg azimuth sector
  EXPECT_GE(min_el, -7.0 - 1e-9);
  EXPECT_LT(min_el, -6.5);
  EXPECT_LE(max_el, 52.0 + 1e-9);
  EXPECT_GT(max_el, 51.5);
}

TEST(ScanPattern, Spinning32HasThirtyTwoBeamsFiringTogether) {
  const ms::LidarSpec spec = ms::lidarSpec(ms::LidarModel::Spinning32);
  std::vector<ms::LidarRay> rays;
  ms::frameRays(spec, 0.0, rays);
  EXPECT_EQ(rays.size(), 32u * 1800u);
  expectTimesInFrameAndSorted(spec, rays);
  std::set<long> elevations;
  for (const auto& r : rays) elevations.insert(std::lround(elevationDeg(r.direction) * 100.0));
  EXPECT_EQ(elevations.size(), 32u);
  EXPECT_EQ(*elevations.begin(), -3067);
  EXPECT_EQ(*elevations.rbegin(), 1067);
  // One firing: 32 rays at one time and one azimuth; the next firing 0.2 deg further round.
  for (std::size_t b = 1; b < 32; ++b) {
    EXPECT_EQ(rays[b].time_offset, rays[0].time_offset);
    EXPECT_NEAR(azimuthDeg(rays[b].direction), azimuthDeg(rays[0].direction), 1e-9);
  }
  EXPECT_NEAR(azimuthDeg(rays[32].direction) - azimuthDeg(rays[0].direction), 0.2, 1e-9);
  EXPECT_NEAR(rays[32].time_offset, 0.1 / 1800.0, 1e-15);
}
