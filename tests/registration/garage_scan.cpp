#include "garage_scan.hpp"

#include <cmath>

#include "mapstation/simulation/random.hpp"
#include "mapstation/simulation/ray_caster.hpp"
#include "mapstation/simulation/scan_pattern.hpp"
#include "mapstation/simulation/scenario.hpp"
#include "mapstation/simulation/trajectory.hpp"
#include "mapstation/simulation/world.hpp"

namespace mapstation::test {
namespace {

namespace ms = mapstation::simulation;

struct Garage {
  ms::Scenario scenario = ms::loadScenario(ms::scenarioPath(ms::findAssetsDir(), "garage"));
  ms::World world = ms::loadWorld(scenario.world_file);
  ms::RayCaster caster{world};
  ms::SimulatedTrajectory trajectory{scenario.trajectory};
};

const Garage& garage() {
  static const Garage g;
  return g;
}

}  // namespace

geometry::Pose3 garageSensorPose(double t) {
  return garage().trajectory.state(t).world_from_body * garage().scenario.imu_from_lidar;
}

std::vector<Eigen::Vector3d> garageScan(const geometry::Pose3& T_world_sensor, double range_noise_sigma,
                                        std::uint64_t seed, std::size_t every) {
  const ms::LidarSpec spec = ms::lidarSpec(ms::LidarModel::Mid360);
  std::vector<ms::LidarRay> rays;
  ms::frameRays(spec, 0.0, rays);
  ms::Random random(seed);
  std::vector<Eigen::Vector3d> points;
  points.reserve(rays.size() / every + 1);
  for (std::size_t i = 0; i < rays.size(); i += every) {
    const Eigen::Vector3d dir = T_world_sensor.linear() * rays[i].direction;
    const auto hit = garage().caster.cast(ms::Ray{T_world_sensor.translation(), dir}, spec.max_range);
    const double noise = range_noise_sigma > 0.0 ? range_noise_sigma * random.gaussian() : 0.0;
    if (!hit || hit->distance < spec.min_range) continue;
    points.push_back((hit->distance + noise) * rays[i].direction);
  }
  return points;
}

std::vector<Eigen::Vector3d> transformed(const geometry::Pose3& T, const std::vector<Eigen::Vector3d>& points) {
  std::vector<Eigen::Vector3d> out;
  out.reserve(points.size());
  for (const auto& p : points) out.push_back(T * p);
  return out;
}

double translationError(const geometry::Pose3& estimate, const geometry::Pose3& truth) {
  return (truth.inverse() * estimate).translation().norm();
}

double rotationErrorDeg(const geometry::Pose3& estimate, const geometry::Pose3& truth) {
  return Eigen::AngleAxisd((truth.inverse() * estimate).linear()).angle() * 180.0 / M_PI;
}

geometry::Pose3 randomPose(double degrees, double metres, std::uint64_t seed) {
  ms::Random random(seed);
  const Eigen::Vector3d axis = Eigen::Vector3d(random.gaussian(), random.gaussian(), random.gaussian()).normalized();
  const Eigen::Vector3d dir = Eigen::Vector3d(random.gaussian(), random.gaussian(), random.gaussian()).normalized();
  geometry::Pose3 T = geometry::Pose3::Identity();
  T.linear() = Eigen::AngleAxisd(degrees * M_PI / 180.0, axis).toRotationMatrix();
  T.translation() = metres * dir;
  return T;
}

GarageRevisitDrive garageRevisitDrive(const std::function<geometry::Pose3(const geometry::Pose3&)>& late_estimate,
                                      std::size_t every) {
  GarageRevisitDrive d;
  const double times[] = {5.0, 6.0, 25.0, 45.0, 46.0};
  for (std::size_t i = 0; i < 5; ++i) {
    const geometry::Pose3 truth = garageSensorPose(times[i]);
    registration::LoopScan s;
    s.id = static_cast<std::int64_t>(10 + i);
    s.time = times[i];
    s.pose = times[i] > 40 ? late_estimate(truth) : truth;
    d.scans.push_back(s);
    d.truth.push_back(truth);
    d.clouds.push_back(garageScan(truth, 0.01, 100 + i, every));
  }
  return d;
}

}  // namespace mapstation::test
