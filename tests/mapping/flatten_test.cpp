// Flatten on hand-made point sets with a known answer: floor, a box, a ramp, a step, a roof
// seen only from above, free space proven by rays only, deskew, and bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "mapstation/mapping/flatten.hpp"

namespace mm = mapstation::mapping;
using mapstation::geometry::Occupancy;
using mapstation::geometry::Pose3;

namespace {

// Points are made in the world and handed over in the sensor frame of a sensor at `origin`.
struct SyntheticScan {
  Eigen::Vector3d origin{0.0, 0.0, 1.0};
  std::vector<Eigen::Vector3d> world;

  void floorPatch(double x0, double x1, double y0, double y1, double step, double (*height)(double, double)) {
    for (double x = x0; x < x1; x += step)
      for (double y = y0; y < y1; y += step) world.emplace_back(x, y, height(x, y));
  }
  // The surface of a box (its bottom face left out), sampled on a lattice that includes the faces.
  void box(double x0, double x1, double y0, double y1, double z0, double z1, double step) {
    const auto n = [step](double a, double b) { return std::max(1, static_cast<int>(std::lround((b - a) / step))); };
    const int nx = n(x0, x1), ny = n(y0, y1), nz = n(z0, z1);
    for (int i = 0; i <= nx; ++i)
      for (int j = 0; j <= ny; ++j)
        for (int k = 0; k <= nz; ++k) {
          const bool surface = i == 0 || i == nx || j == 0 || j == ny || k == nz;
          if (surface) {
            world.emplace_back(x0 + (x1 - x0) * i / nx, y0 + (y1 - y0) * j / ny, z0 + (z1 - z0) * k / nz);
          }
        }
  }
  // Removes the floor points (z = 0) strictly inside a footprint: the floor an object hides.
  void hideFloorUnder(double x0, double x1, double y0, double y1) {
    world.erase(std::remove_if(world.begin(), world.end(),
                               [&](const Eigen::Vector3d& p) {
                                 return p.z() == 0.0 && p.x() > x0 && p.x() < x1 && p.y() > y0 && p.y() < y1;
                               }),
                world.end());
  }
  std::vector<Eigen::Vector3d> sensorPoints() const {
    std::vector<Eigen::Vector3d> out;
    for (const auto& p : world) out.push_back(p - origin);
    return out;
  }
  Pose3 pose() const {
    Pose3 t = Pose3::Identity();
    t.translation() = origin;
    return t;
  }
};

double flat(double, double) { return 0.0; }

mm::FlattenResult flatten(const SyntheticScan& scan, const mm::FlattenOptions& options = {}) {
  const auto points = scan.sensorPoints();
  mm::Flattener flattener(options, mm::Flattener::areaFor({scan.pose()}, options));
  mm::FlattenScan s;
  s.points = &points;
  s.pose_begin = s.pose_end = scan.pose();
  flattener.addScan(s);
  return flattener.finish();
}

Occupancy cellAt(const mm::FlattenResult& r, double x, double y) {
  const int cx = static_cast<int>(std::floor((x - r.grid.origin_x) / r.grid.resolution));
  const int cy = static_cast<int>(std::floor((y - r.grid.origin_y) / r.grid.resolution));
  if (!r.grid.inside(cx, cy)) return Occupancy::Unknown;
  return r.grid.at(cx, cy);
}

}  // namespace

TEST(Flatten, FloorIsFreeBoxIsOccupiedRestUnknown) {
  SyntheticScan scan;
  scan.floorPatch(-2.0, 4.0, -2.0, 4.0, 0.02, flat);
  scan.box(1.0, 1.5, 1.0, 1.5, 0.0, 1.0, 0.02);
  mm::FlattenOptions options;
  options.max_range = 10.0;
  const auto r = flatten(scan, options);
  ASSERT_TRUE(r.converged) << r.message;
  EXPECT_EQ(cellAt(r, 1.25, 1.25), Occupancy::Occupied);  // the box top is 1 m above the floor
  EXPECT_EQ(cellAt(r, 1.02, 1.25), Occupancy::Occupied);  // its side
  EXPECT_EQ(cellAt(r, 0.5, 0.5), Occupancy::Free);
  EXPECT_EQ(cellAt(r, 3.5, -1.5), Occupancy::Free);
  EXPECT_EQ(cellAt(r, 6.0, 6.0), Occupancy::Unknown);  // never seen (outside the crop)
  // 0.5 x 0.5 m box: 10 x 10 cells (+1 row/column for the faces on a cell border).
  EXPECT_GE(r.occupied, 100u);
  EXPECT_LE(r.occupied, 121u + 20u);
  // 36 m2 of floor minus the box, minus its shadow: the synthetic floor behind the box is
  // "seen" through it by rays that pass below the box's lowest point, as the floor under a
  // car body is seen through the gap under it; that floor proves nothing and stays unknown.
  EXPECT_LT(r.freeArea(), 36.0 - 0.25);
  EXPECT_GT(r.freeArea(), 30.0);
  EXPECT_NE(cellAt(r, 1.6, 1.6), Occupancy::Free);
  mm::FlattenOptions no_rays = options;
  no_rays.trace_rays = false;  // without rays there is no shadow test
  EXPECT_NEAR(flatten(scan, no_rays).freeArea(), 36.0 - 0.25, 0.5);
  EXPECT_NEAR(r.floor[r.floor.size() / 2], 0.0, 0.03);
}

TEST(Flatten, HeightBandDecides) {
  SyntheticScan scan;
  scan.floorPatch(-2.0, 3.0, -2.0, 3.0, 0.02, flat);
  scan.hideFloorUnder(0.8, 1.6, 0.8, 1.6);
  scan.box(0.8, 1.6, 0.8, 1.6, 0.0, 0.05, 0.02);   // floor marking / mat: below min_height
  scan.box(-1.5, -1.0, 1.0, 1.4, 2.2, 2.3, 0.02);  // a duct above max_height, no support below
  const auto r = flatten(scan);
  ASSERT_TRUE(r.converged) << r.message;
  EXPECT_EQ(cellAt(r, 1.2, 1.2), Occupancy::Free);
  EXPECT_EQ(cellAt(r, -1.25, 1.2), Occupancy::Free);
  // The 5 cm mat is a floor step the growth takes (it is drivable); it turns into an obstacle
  // when the band starts lower and the floor may not step by 5 cm.
  mm::FlattenOptions low;
  low.min_height = 0.03;
  low.floor_tolerance = 0.03;
  EXPECT_EQ(cellAt(flatten(scan, low), 1.2, 1.2), Occupancy::Free);
  low.max_floor_slope_deg = 5.0;
  low.floor_step_tolerance = 0.01;
  EXPECT_EQ(cellAt(flatten(scan, low), 1.2, 1.2), Occupancy::Occupied);
  mm::FlattenOptions tall;
  tall.max_height = 2.5;
  EXPECT_EQ(cellAt(flatten(scan, tall), -1.25, 1.2), Occupancy::Occupied);
}

TEST(Flatten, RampIsFollowedStepIsNot) {
  SyntheticScan scan;
  // Flat for x < 1, a 10 deg ramp from x = 1 to 3 (rises 0.35 m), then a 0.3 m step platform
  // for y > 2 that has no ramp to it.
  scan.floorPatch(-2.0, 3.0, -2.0, 2.0, 0.02, [](double x, double) {
    return x < 1.0 ? 0.0 : std::tan(10.0 * M_PI / 180.0) * (x - 1.0);
  });
  scan.floorPatch(-2.0, 0.5, 2.0, 3.0, 0.02, [](double, double) { return 0.3; });
  const auto r = flatten(scan);
  ASSERT_TRUE(r.converged) << r.message;
  EXPECT_EQ(cellAt(r, 0.5, 0.0), Occupancy::Free);
  EXPECT_EQ(cellAt(r, 2.0, 0.0), Occupancy::Free);  // 0.18 m up the ramp
  EXPECT_EQ(cellAt(r, 2.9, 1.0), Occupancy::Free);  // 0.33 m up
  EXPECT_EQ(cellAt(r, -1.0, 2.5), Occupancy::Occupied);  // the platform is 0.3 m up, no way there
  // A ramp steeper than max_floor_slope_deg is an obstacle where it rises above min_height.
  mm::FlattenOptions strict;
  strict.max_floor_slope_deg = 2.0;
  strict.floor_step_tolerance = 0.01;
  const auto s = flatten(scan, strict);
  EXPECT_EQ(cellAt(s, 2.9, 1.0), Occupancy::Occupied);
}

TEST(Flatten, RoofSeenOnlyFromAboveIsAnObstacle) {
  // A car roof at 1.45 m whose sides and the floor under it are never seen: its height level
  // is far from the neighbours' floor, so the floor there is inherited and the roof is in band.
  SyntheticScan scan;
  scan.origin = {0.0, 0.0, 2.0};
  scan.floorPatch(-3.0, 3.0, -3.0, 3.0, 0.02, [](double x, double y) {
    return (x > 1.0 && x < 2.0 && y > -0.5 && y < 0.5) ? std::nan("") : 0.0;
  });
  scan.world.erase(std::remove_if(scan.world.begin(), scan.world.end(),
                                  [](const Eigen::Vector3d& p) { return std::isnan(p.z()); }),
                   scan.world.end());
  scan.floorPatch(1.0, 2.0, -0.5, 0.5, 0.02, [](double, double) { return 1.45; });
  mm::FlattenOptions options;
  options.trace_rays = false;
  const auto r = flatten(scan, options);
  ASSERT_TRUE(r.converged) << r.message;
  EXPECT_EQ(cellAt(r, 1.5, 0.0), Occupancy::Occupied);
  EXPECT_EQ(cellAt(r, 0.5, 0.0), Occupancy::Free);
  EXPECT_NEAR(r.floor_cells_grown > 0, true, 0);
}

TEST(Flatten, RaysProveFreeWhereNoFloorWasSeen) {
  // Floor seen only near the sensor; a wall at x = 3: the cells between are free only by rays
  // (those to the wall's foot pass x = 2 at 0.17 m, below ray_max_height).
  SyntheticScan scan;
  scan.origin = {0.0, 0.0, 0.5};
  scan.floorPatch(-1.0, 1.0, -1.0, 1.0, 0.02, flat);
  scan.box(3.0, 3.0, -1.0, 1.0, 0.0, 2.0, 0.02);
  mm::FlattenOptions options;
  const auto with_rays = flatten(scan, options);
  ASSERT_TRUE(with_rays.converged) << with_rays.message;
  EXPECT_EQ(cellAt(with_rays, 2.0, 0.0), Occupancy::Free);
  EXPECT_EQ(cellAt(with_rays, 3.01, 0.0), Occupancy::Occupied);
  EXPECT_EQ(cellAt(with_rays, 3.5, 0.0), Occupancy::Unknown);  // behind the wall
  EXPECT_GT(with_rays.rays, 0u);
  options.trace_rays = false;
  const auto without = flatten(scan, options);
  EXPECT_EQ(cellAt(without, 2.0, 0.0), Occupancy::Unknown);
  EXPECT_EQ(without.rays, 0u);
}

TEST(Flatten, DeskewPlacesPointsByTheirOwnTime) {
  // The sensor moves 1 m along x during the scan; a pole at x = 2 is seen at the start (from
  // x = 0, 2 m ahead) and at the end (from x = 1, 1 m ahead). Deskewed, both land on the pole.
  mm::FlattenOptions options;
  options.trace_rays = false;
  Pose3 begin = Pose3::Identity(), end = Pose3::Identity();
  begin.translation() = Eigen::Vector3d(0, 0, 1);
  end.translation() = Eigen::Vector3d(1, 0, 1);
  std::vector<Eigen::Vector3d> points;
  mm::FlattenScan scan;
  for (double z = 0.2; z < 1.5; z += 0.02) {
    points.emplace_back(2.0, 0.0, z - 1.0);  // seen at fraction 0 from x = 0
    scan.fraction.push_back(0.0f);
    points.emplace_back(1.0, 0.0, z - 1.0);  // seen at fraction 1 from x = 1
    scan.fraction.push_back(1.0f);
  }
  for (double x = -1.0; x < 4.0; x += 0.02)
    for (double y = -1.0; y < 1.0; y += 0.02) {
      points.emplace_back(x - 1.0, y, -1.0);  // floor, seen at the end
      scan.fraction.push_back(1.0f);
    }
  scan.points = &points;
  scan.pose_begin = begin;
  scan.pose_end = end;
  mm::Flattener flattener(options, mm::Flattener::areaFor({begin, end}, options));
  flattener.addScan(scan);
  const auto r = flattener.finish();
  ASSERT_TRUE(r.converged) << r.message;
  EXPECT_EQ(cellAt(r, 2.01, 0.01), Occupancy::Occupied);
  EXPECT_EQ(cellAt(r, 3.01, 0.01), Occupancy::Free);  // where the undeskewed start points would go
  options.deskew = false;
  mm::Flattener plain(options, mm::Flattener::areaFor({begin, end}, options));
  plain.addScan(scan);
  EXPECT_EQ(cellAt(plain.finish(), 3.01, 0.01), Occupancy::Occupied);
}

TEST(Flatten, NoFloorBelowTheSensorIsReported) {
  SyntheticScan scan;
  scan.box(1.0, 1.5, 1.0, 1.5, 1.5, 2.5, 0.05);  // only things above the sensor
  const auto r = flatten(scan);
  EXPECT_FALSE(r.converged);
  EXPECT_NE(r.message.find("no floor found"), std::string::npos) << r.message;
  EXPECT_NE(r.summary().find("flatten failed"), std::string::npos);
}

TEST(Flatten, OptionsAreValidated) {
  EXPECT_EQ(mm::FlattenOptions{}.validate(), "");
  mm::FlattenOptions o;
  o.resolution = 0.0;
  EXPECT_NE(o.validate().find("resolution"), std::string::npos);
  o = {};
  o.max_height = 0.05;
  EXPECT_NE(o.validate().find("max_height"), std::string::npos);
  o = {};
  o.floor_cell = 0.01;
  EXPECT_NE(o.validate().find("floor_cell"), std::string::npos);
  o = {};
  o.max_floor_slope_deg = 85;
  EXPECT_NE(o.validate().find("max_floor_slope_deg"), std::string::npos);
  o = {};
  o.min_obstacle_points = 0;
  EXPECT_NE(o.validate().find("min_obstacle_points"), std::string::npos);
  o.resolution = -1;
  EXPECT_THROW(mm::Flattener(o, Eigen::AlignedBox2d(Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 1))),
               std::invalid_argument);
  EXPECT_THROW(mm::Flattener(mm::FlattenOptions{}, Eigen::AlignedBox2d()), std::invalid_argument);
}
