// Exact ray-primitive intersections with known answers, distances, and the BVH agreeing with
// brute force on the real worlds.
#include <gtest/gtest.h>

#include <cmath>

#include "mapstation/simulation/primitives.hpp"
#include "mapstation/simulation/random.hpp"
#include "mapstation/simulation/ray_caster.hpp"
#include "mapstation/simulation/scenario.hpp"
#include "mapstation/simulation/world.hpp"

namespace ms = mapstation::simulation;
using Eigen::Vector3d;

namespace {

ms::Ray ray(const Vector3d& origin, const Vector3d& direction) { return {origin, direction.normalized()}; }

void expectNear(const Vector3d& a, const Vector3d& b, double tol = 1e-12) {
  EXPECT_LT((a - b).norm(), tol) << a.transpose() << " vs " << b.transpose();
}

}  // namespace

TEST(RayCasting, AxisAlignedBoxFrontFaceAndFromInside) {
  ms::Box box;
  box.half_size = Vector3d::Ones();
  const auto hit = ms::intersect(box, ray({-5, 0.2, 0.3}, {1, 0, 0}), 100.0);
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->distance, 4.0, 1e-12);
  expectNear(hit->normal, {-1, 0, 0});
  // From inside, the ray meets the far face; the normal faces back to the sensor.
  const auto inside = ms::intersect(box, ray({0, 0, 0}, {0, 0, 1}), 100.0);
  ASSERT_TRUE(inside);
  EXPECT_NEAR(inside->distance, 1.0, 1e-12);
  expectNear(inside->normal, {0, 0, -1});
  EXPECT_FALSE(ms::intersect(box, ray({-5, 1.5, 0}, {1, 0, 0}), 100.0));  // passes beside
  EXPECT_FALSE(ms::intersect(box, ray({-5, 0, 0}, {1, 0, 0}), 3.9));      // beyond max distance
  EXPECT_FALSE(ms::intersect(box, ray({5, 0, 0}, {1, 0, 0}), 100.0));     // box behind the ray
}

TEST(RayCasting, RotatedBoxHitsTheRotatedFace) {
  ms::Box box;
  box.half_size = Vector3d::Ones();
  box.rotation = Eigen::AngleAxisd(M_PI / 4, Vector3d::UnitZ()).toRotationMatrix();
  // With y = 0.1 the ray enters through the face y' = +1 at x = 0.1 - sqrt(2).
  const auto hit = ms::intersect(box, ray({-5, 0.1, 0}, {1, 0, 0}), 100.0);
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->distance, 5.0 + 0.1 - std::sqrt(2.0), 1e-12);
  expectNear(hit->normal, Vector3d(-1, 1, 0).normalized());
}

TEST(RayCasting, CylinderSideCapsAndMisses) {
  ms::Cylinder c;  // vertical, base at the origin
  c.length = 2.0;
  c.radius = 1.0;
  auto side = ms::intersect(c, ray({-5, 0, 1}, {1, 0, 0}), 100.0);
  ASSERT_TRUE(side);
  EXPECT_NEAR(side->distance, 4.0, 1e-12);
  expectNear(side->normal, {-1, 0, 0});
  auto top = ms::intersect(c, ray({0.5, 0, 5}, {0, 0, -1}), 100.0);
  ASSERT_TRUE(top);
  EXPECT_NEAR(top->distance, 3.0, 1e-12);
  expectNear(top->normal, {0, 0, 1});
  auto bottom = ms::intersect(c, ray({0.3, 0.2, -3}, {0, 0, 1}), 100.0);
  ASSERT_TRUE(bottom);
  EXPECT_NEAR(bottom->distance, 3.0, 1e-12);
  expectNear(bottom->normal, {0, 0, -1});
  // Oblique, from (3, 0, 3) towards the origin: at the top cap's height (z = 2) the ray is still
  // outside the radius (x = 2), so it enters through the side at x = 1, z = 1.
  auto oblique = ms::intersect(c, ray({3, 0, 3}, {-1, 0, -1}), 100.0);
  ASSERT_TRUE(oblique);
  EXPECT_NEAR(oblique->distance, 2.0 * std::sqrt(2.0), 1e-12);
  expectNear(oblique->normal, {1, 0, 0});
  EXPECT_FALSE(ms::intersect(c, ray({-5, 1.5, 1}, {1, 0, 0}), 100.0));
  EXPECT_FALSE(ms::intersect(c, ray({-5, 0, 2.5}, {1, 0, 0}), 100.0));  // above the top cap
  EXPECT_FALSE(ms::intersect(c, ray({1.5, 0, -3}, {0, 0, 1}), 100.0));  // parallel, outside

  ms::Cylinder pipe;  // horizontal along +x at height 2
  pipe.base = {0, 0, 2};
  pipe.axis = {1, 0, 0};
  pipe.length = 10;
  pipe.radius = 0.1;
  auto under = ms::intersect(pipe, ray({5, 0, 0}, {0, 0, 1}), 100.0);
  ASSERT_TRUE(under);
  EXPECT_NEAR(under->distance, 1.9, 1e-12);
  expectNear(under->normal, {0, 0, -1});
}

TEST(RayCasting, QuadIsTwoSidedAndBounded) {
  ms::Quad q;  // unit square in z = 0
  auto down = ms::intersect(q, ray({0.5, 0.5, 2}, {0, 0, -1}), 100.0);
  ASSERT_TRUE(down);
  EXPECT_NEAR(down->distance, 2.0, 1e-12);
  expectNear(down->normal, {0, 0, 1});
  auto up = ms::intersect(q, ray({0.25, 0.75, -1}, {0, 0, 1}), 100.0);
  ASSERT_TRUE(up);
  expectNear(up->normal, {0, 0, -1});
  EXPECT_FALSE(ms::intersect(q, ray({1.5, 0.5, 2}, {0, 0, -1}), 100.0));
  EXPECT_FALSE(ms::intersect(q, ray({0.5, 0.5, 2}, {1, 0, 0}), 100.0));  // parallel
  // A sloped ramp: rising 1.2 m over 8 m; a vertical ray meets it at the interpolated height.
  ms::Quad ramp{{13, 25, 0}, {-8, 0, 1.2}, {0, 4, 0}};
  auto on_ramp = ms::intersect(ramp, ray({9, 27, 3}, {0, 0, -1}), 100.0);
  ASSERT_TRUE(on_ramp);
  EXPECT_NEAR(on_ramp->distance, 3.0 - 0.6, 1e-12);
}

TEST(RayCasting, DistancesToShapes) {
  ms::Box box;
  box.half_size = Vector3d::Ones();
  EXPECT_NEAR(ms::distance(box, {3, 0, 0}), 2.0, 1e-12);
  EXPECT_NEAR(ms::distance(box, {2, 2, 1}), std::sqrt(2.0), 1e-12);
  EXPECT_EQ(ms::distance(box, {0.5, 0, 0}), 0.0);
  ms::Cylinder c;
  c.length = 2;
  c.radius = 1;
  EXPECT_NEAR(ms::distance(c, {3, 0, 1}), 2.0, 1e-12);
  EXPECT_NEAR(ms::distance(c, {0, 0, 3}), 1.0, 1e-12);
  EXPECT_NEAR(ms::distance(c, {4, 0, 6}), 5.0, 1e-12);  // to the rim: (3, 4)
  ms::Quad q;
  EXPECT_NEAR(ms::distance(q, {0.5, 0.5, 2}), 2.0, 1e-12);
  EXPECT_NEAR(ms::distance(q, {2, 0.5, 0}), 1.0, 1e-12);
  EXPECT_NEAR(ms::distance(q, {-3, -4, 0}), 5.0, 1e-12);
}

TEST(RayCasting, BoundsContainTheShapes) {
  ms::Cylinder tilted;
  tilted.axis = Vector3d(1, 1, 1).normalized();
  tilted.length = 3;
  tilted.radius = 0.5;
  const auto box = ms::bounds(tilted);
  ms::Random random(7);
  for (int i = 0; i < 2000; ++i) {
    // Points on the cylinder surface (rim circles) must be inside the bounds.
    const double angle = 2 * M_PI * random.uniform(), along = tilted.length * random.uniform();
    const Vector3d u = tilted.axis.unitOrthogonal(), v = tilted.axis.cross(u);
    const Vector3d p = tilted.base + along * tilted.axis + tilted.radius * (std::cos(angle) * u + std::sin(angle) * v);
    EXPECT_TRUE(box.exteriorDistance(p) < 1e-12);
  }
}

// The hierarchy must return exactly what testing every primitive returns.
void expectBvhMatchesBruteForce(const std::string& scenario_name, int rays) {
  const auto assets = ms::findAssetsDir();
  const auto scenario = ms::loadScenario(ms::scenarioPath(assets, scenario_name));
  const ms::World world = ms::loadWorld(scenario.world_file);
  const ms::RayCaster caster(world);
  const auto bounds = world.bounds();
  ms::Random random(42);
  int hits = 0;
  for (int i = 0; i < rays; ++i) {
    Vector3d origin;
    for (int k = 0; k < 3; ++k) {
      origin[k] = bounds.min()[k] + 0.5 + (bounds.sizes()[k] - 1.0) * random.uniform();
    }
    Vector3d dir(random.gaussian(), random.gaussian(), random.gaussian());
    const ms::Ray r{origin, dir.normalized()};
    const auto fast = caster.cast(r, 150.0);
    const auto slow = caster.castBruteForce(r, 150.0);
    ASSERT_EQ(fast.has_value(), slow.has_value()) << "ray " << i;
    if (!fast) continue;
    ++hits;
    EXPECT_NEAR(fast->distance, slow->distance, 1e-12) << "ray " << i;
  }
  EXPECT_GT(hits, rays * 9 / 10);  // closed buildings: nearly every ray hits something
}

TEST(RayCasting, BvhMatchesBruteForceInTheGarage) { expectBvhMatchesBruteForce("garage", 3000); }
TEST(RayCasting, BvhMatchesBruteForceInTheWarehouse) { expectBvhMatchesBruteForce("warehouse", 600); }
