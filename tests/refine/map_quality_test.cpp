// Map sharpness figures: an aligned map is thinner and has lower entropy than a misaligned one;
// pose change; options are checked.
#include <gtest/gtest.h>

#include "mapstation/refine/map_quality.hpp"
#include "synthetic_scans.hpp"

namespace mr = mapstation::refine;

TEST(MapQuality, AlignedMapIsThinnerAndHasLowerEntropy) {
  const auto room = mapstation::test::roomScans(4, 20000, 0.005, 4);
  const auto off = mapstation::test::perturbed(room.truth, 0.03, 0.3, 8);
  mr::MapQualityOptions o;
  o.threads = 2;
  const mr::MapQuality good = mr::measureMapQuality(room.scans, room.truth, o);
  const mr::MapQuality bad = mr::measureMapQuality(room.scans, off, o);
  EXPECT_EQ(good.points, 80000u);
  EXPECT_GT(good.planar_buckets, 500u);
  EXPECT_GT(good.entropy_points, 20000u);
  // 5 mm range noise: the planes' smallest eigenvalue is about (5 mm)^2.
  EXPECT_LT(good.mean_plane_sigma, 0.008);
  EXPECT_GT(bad.mean_plane_thickness, 3.0 * good.mean_plane_thickness);
  EXPECT_LT(good.mean_map_entropy, bad.mean_map_entropy);
  EXPECT_NE(good.summary().find("MME"), std::string::npos);
}

// The map is kept as float offsets from the first scan's position, its grids anchored there: a
// georeferenced session (UTM-sized coordinates, where a float itself has half-metre steps and the
// grid keys would overflow) measures as it does at the origin.
TEST(MapQuality, GeoreferencedCoordinatesMeasureAsAtTheOrigin) {
  const auto room = mapstation::test::roomScans(3, 10000, 0.005, 9);
  mr::MapQualityOptions o;
  o.threads = 1;
  const mr::MapQuality here = mr::measureMapQuality(room.scans, room.truth, o);
  auto far = room.truth;
  for (auto& pose : far) pose.pretranslate(Eigen::Vector3d(399999.87, 5400000.31, 102.4));
  const mr::MapQuality there = mr::measureMapQuality(room.scans, far, o);
  EXPECT_EQ(there.points, here.points);
  EXPECT_NEAR(there.planar_buckets, here.planar_buckets, 0.01 * here.planar_buckets);
  EXPECT_NEAR(there.mean_plane_thickness, here.mean_plane_thickness, 0.01 * here.mean_plane_thickness);
  EXPECT_NEAR(there.mean_map_entropy, here.mean_map_entropy, 1e-3 * std::abs(here.mean_map_entropy));
}

TEST(MapQuality, EntropyQueriesAreSpreadAndCapped) {
  const auto room = mapstation::test::roomScans(2, 10000, 0.005, 6);
  mr::MapQualityOptions o;
  o.max_entropy_queries = 1000;
  const mr::MapQuality q = mr::measureMapQuality(room.scans, room.truth, o);
  EXPECT_LE(q.entropy_points, 1000u);
  EXPECT_GT(q.entropy_points, 900u);
}

TEST(MapQuality, PoseChangeAndBadInput) {
  using mapstation::geometry::poseFromRodrigues;
  const std::vector<mapstation::geometry::Pose3> a = {poseFromRodrigues({0, 0, 0}, {0, 0, 0}),
                                                      poseFromRodrigues({1, 0, 0}, {0, 0, 0})};
  const std::vector<mapstation::geometry::Pose3> b = {poseFromRodrigues({0, 0, 0.02}, {0, 0, 0}),
                                                      poseFromRodrigues({1, 0.1, 0}, {0, 0, 0.01})};
  const mr::PoseChange c = mr::poseChange(a, b);
  EXPECT_NEAR(c.max_translation, 0.1, 1e-12);
  EXPECT_EQ(c.max_translation_scan, 1u);
  EXPECT_NEAR(c.mean_translation, 0.06, 1e-12);
  EXPECT_NEAR(c.max_rotation, 0.01, 1e-12);
  EXPECT_THROW(mr::poseChange(a, {}), std::invalid_argument);
  mr::MapQualityOptions o;
  o.entropy_radius = -1.0;
  EXPECT_THROW(mr::measureMapQuality({}, {}, o), std::invalid_argument);
  EXPECT_THROW(mr::measureMapQuality({{}}, {}, {}), std::invalid_argument);
}
