// The LiDAR simulator in a test room: returns lie on the surfaces when each point is placed
// with the pose at its own time (and not with one pose per scan: motion distortion is real),
// range noise has the configured spread, ranges and intensities behave as specified.
#include <gtest/gtest.h>

#include <cmath>

#include "mapstation/simulation/lidar_simulator.hpp"
#include "mapstation/simulation/scenario.hpp"
#include "test_data.hpp"

namespace ms = mapstation::simulation;
using Eigen::Vector3d;

namespace {

struct Room {
  ms::Scenario scenario = ms::loadScenario(mapstation::test::testDataFile("simulation/room_scenario.json"));
  ms::World world = ms::loadWorld(scenario.world_file);
  ms::RayCaster caster{world};
  ms::SimulatedTrajectory trajectory{scenario.trajectory};

  ms::LidarSimulationOptions options(ms::LidarModel model, double noise) const {
    ms::LidarSimulationOptions o;
    o.spec = ms::lidarSpec(model);
    o.range_noise_sigma = noise;
    o.imu_from_lidar = scenario.imu_from_lidar;
    return o;
  }
};

// Mean distance of the scan's points to the world when placed with per-point or fixed poses.
double meanSurfaceDistance(const Room& room, const ms::LidarSimulator& lidar, const ms::SimulatedScan& scan,
                           bool per_point_pose) {
  double sum = 0.0;
  const auto fixed = lidar.worldFromLidar(scan.t_end);
  for (std::size_t i = 0; i < scan.cloud.size(); i += 7) {
    const auto pose = per_point_pose ? lidar.worldFromLidar(scan.t_begin + scan.cloud.time[i]) : fixed;
    sum += room.world.clearance(pose * scan.cloud.points[i]);
  }
  return sum / static_cast<double>((scan.cloud.size() + 6) / 7);
}

}  // namespace

TEST(LidarSimulator, PointsAreInTheSensorFrameAtTheirOwnTime) {
  const Room room;
  for (auto model : {ms::LidarModel::Avia, ms::LidarModel::Mid360, ms::LidarModel::Spinning32}) {
    const ms::LidarSimulator lidar(room.caster, room.trajectory, room.options(model, 0.0));
    // Scan 40 = t in [4.0, 4.1): walking at 1 m/s through the first corner.
    const ms::SimulatedScan scan = lidar.scan(40, 3);
    ASSERT_GT(scan.cloud.size(), scan.rays * 9 / 10) << ms::lidarModelName(model);
    ASSERT_TRUE(scan.cloud.isConsistent());
    ASSERT_TRUE(scan.cloud.hasTime() && scan.cloud.hasIntensity());
    EXPECT_EQ(scan.cloud.size() + scan.no_return + scan.too_close, scan.rays);
    EXPECT_GE(*std::min_element(scan.cloud.time.begin(), scan.cloud.time.end()), 0.0);
    EXPECT_LT(*std::max_element(scan.cloud.time.begin(), scan.cloud.time.end()), 0.1);
    const double exact = meanSurfaceDistance(room, lidar, scan, true);
    const double one_pose = meanSurfaceDistance(room, lidar, scan, false);
    EXPECT_LT(exact, 1e-5) << ms::lidarModelName(model);     // on the surfaces (no noise)
    EXPECT_GT(one_pose, 0.01) << ms::lidarModelName(model);  // skewed by the motion in 0.1 s
  }
}

TEST(LidarSimulator, RangeNoiseHasTheConfiguredSpread) {
  const Room room;
  const ms::LidarSimulator noisy(room.caster, room.trajectory, room.options(ms::LidarModel::Avia, 0.02));
  const ms::LidarSimulator exact(room.caster, room.trajectory, room.options(ms::LidarModel::Avia, 0.0));
  // Standing still (t < 0.5 s), the same rays hit the same spots: the range difference is noise.
  const auto a = noisy.scan(2, 11), b = exact.scan(2, 11);
  ASSERT_EQ(a.cloud.size(), b.cloud.size());
  double sum = 0.0, sum_sq = 0.0;
  for (std::size_t i = 0; i < a.cloud.size(); ++i) {
    const double e = a.cloud.points[i].norm() - b.cloud.points[i].norm();
    sum += e;
    sum_sq += e * e;
  }
  const double n = static_cast<double>(a.cloud.size());
  EXPECT_NEAR(sum / n, 0.0, 0.001);
  EXPECT_NEAR(std::sqrt(sum_sq / n - (sum / n) * (sum / n)), 0.02, 0.001);
}

TEST(LidarSimulator, NoReturnBeyondMaxRangeOrInsideTheBlindZone) {
  nlohmann::json far = nlohmann::json::parse(R"({"name":"far","surfaces":{"a":50},"primitives":[
      {"type":"box","min":[80,-100,-100],"max":[81,100,100],"surface":"a"}]})");
  const ms::World far_world = ms::worldFromJson(far, "far.json");
  const ms::RayCaster far_caster(far_world);
  ms::TrajectoryOptions t;
  t.path.waypoints = {{0, 0}, {4, 0}, {4, 4}, {0, 4}};
  t.path.corner_radius = 1.0;
  const ms::SimulatedTrajectory trajectory(t);
  ms::LidarSimulationOptions o;
  o.spec = ms::lidarSpec(ms::LidarModel::Mid360);  // 70 m: the wall at 78 m is out of reach
  const ms::SimulatedScan none = ms::LidarSimulator(far_caster, trajectory, o).scan(0, 1);
  EXPECT_EQ(none.cloud.size(), 0u);
  EXPECT_EQ(none.no_return, none.rays);
  o.spec = ms::lidarSpec(ms::LidarModel::Avia);  // 190 m: now the wall returns
  const ms::SimulatedScan some = ms::LidarSimulator(far_caster, trajectory, o).scan(0, 1);
  EXPECT_GT(some.cloud.size(), some.rays / 2);
  for (const auto& p : some.cloud.points) ASSERT_LE(p.norm(), 190.0 + 0.2);

  nlohmann::json cell = nlohmann::json::parse(R"({"name":"cell","surfaces":{"a":50},"primitives":[
      {"type":"box","min":[1.5,-0.5,0],"max":[2.5,0.5,2],"surface":"a"}]})");
  const ms::World cell_world = ms::worldFromJson(cell, "cell.json");
  const ms::RayCaster cell_caster(cell_world);
  // The trajectory starts at (2, 0), 1 m up: inside the box, within the Avia's 1 m blind zone.
  const ms::SimulatedScan blind = ms::LidarSimulator(cell_caster, trajectory, o).scan(0, 1);
  EXPECT_EQ(blind.cloud.size(), 0u);
  EXPECT_EQ(blind.too_close, blind.rays);
}

TEST(LidarSimulator, IntensityFollowsTheSurfaceType) {
  EXPECT_EQ(ms::intensityFor(100.0, 1.0), 100.0f);
  EXPECT_EQ(ms::intensityFor(100.0, 0.0), 40.0f);
  EXPECT_EQ(ms::intensityFor(255.0, -1.0), 255.0f);
  const Room room;
  const ms::LidarSimulator lidar(room.caster, room.trajectory, room.options(ms::LidarModel::Mid360, 0.0));
  const ms::SimulatedScan scan = lidar.scan(1, 1);
  const auto pose = lidar.worldFromLidar(scan.t_begin);  // standing still
  float bright_max = 0, dull_max = 0;
  for (std::size_t i = 0; i < scan.cloud.size(); ++i) {
    const Vector3d w = pose * scan.cloud.points[i];
    (w.x() > 9.99 ? bright_max : dull_max) = std::max(w.x() > 9.99 ? bright_max : dull_max, scan.cloud.intensity[i]);
  }
  EXPECT_GT(bright_max, 150.0f);  // east wall: reflectivity 200
  EXPECT_LE(dull_max, 20.0f);     // everything else: 20
}

TEST(LidarSimulator, ScansAreReproducibleAndSeedDependent) {
  const Room room;
  const ms::LidarSimulator lidar(room.caster, room.trajectory, room.options(ms::LidarModel::Avia, 0.02));
  const auto a = lidar.scan(12, 5), b = lidar.scan(12, 5), c = lidar.scan(12, 6), d = lidar.scan(13, 5);
  EXPECT_EQ(a.cloud.points, b.cloud.points);
  EXPECT_EQ(a.cloud.intensity, b.cloud.intensity);
  EXPECT_NE(a.cloud.points, c.cloud.points);
  EXPECT_DOUBLE_EQ(d.t_begin, 1.3);
  EXPECT_DOUBLE_EQ(d.t_end, 1.4);
}
