#include "synthetic_scans.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include "mapstation/geometry/rotation.hpp"
#include "mapstation/simulation/lidar_simulator.hpp"
#include "mapstation/simulation/scenario.hpp"

namespace mapstation::test {
namespace {

struct Rect {  // a planar patch: origin + u * [0, 1] + v * [0, 1]
  Eigen::Vector3d origin, u, v;
  double area() const { return u.cross(v).norm(); }
};

std::vector<Rect> room() {
  using V = Eigen::Vector3d;
  std::vector<Rect> r = {
      {V(0, 0, 0), V(12, 0, 0), V(0, 8, 0)},  // floor
      {V(0, 0, 3), V(12, 0, 0), V(0, 8, 0)},  // ceiling
      {V(0, 0, 0), V(12, 0, 0), V(0, 0, 3)},  // walls
      {V(0, 8, 0), V(12, 0, 0), V(0, 0, 3)},
      {V(0, 0, 0), V(0, 8, 0), V(0, 0, 3)},
      {V(12, 0, 0), V(0, 8, 0), V(0, 0, 3)},
  };
  // Two 0.6 m pillars and a ramp-like slanted panel, so no direction is degenerate.
  for (const V& c : {V(4, 3, 0), V(8, 5.5, 0)}) {
    r.push_back({c, V(0.6, 0, 0), V(0, 0, 3)});
    r.push_back({c + V(0, 0.6, 0), V(0.6, 0, 0), V(0, 0, 3)});
    r.push_back({c, V(0, 0.6, 0), V(0, 0, 3)});
    r.push_back({c + V(0.6, 0, 0), V(0, 0.6, 0), V(0, 0, 3)});
  }
  r.push_back({V(10, 1, 0.5), V(1.5, 0, 1.0), V(0, 2, 0)});
  return r;
}

}  // namespace

SyntheticScans roomScans(std::size_t count, std::size_t points_per_scan, double noise, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::normal_distribution<double> gauss(0.0, 1.0);
  const std::vector<Rect> rects = room();
  std::vector<double> cumulative;
  double total = 0.0;
  for (const Rect& r : rects) cumulative.push_back(total += r.area());
  SyntheticScans out;
  for (std::size_t i = 0; i < count; ++i) {
    const double s = count > 1 ? static_cast<double>(i) / (count - 1) : 0.0;
    const Eigen::Vector3d position(3.0 + 4.0 * s, 2.0 + 1.5 * std::sin(3.0 * s), 1.2 + 0.1 * s);
    const geometry::Pose3 pose = geometry::poseFromRodrigues(position, Eigen::Vector3d(0.02 * s, -0.01, 0.8 * s));
    out.truth.push_back(pose);
    std::vector<Eigen::Vector3d> scan;
    const geometry::Pose3 inverse = pose.inverse();
    while (scan.size() < points_per_scan) {
      const double pick = unit(rng) * total;
      const std::size_t k = std::lower_bound(cumulative.begin(), cumulative.end(), pick) - cumulative.begin();
      const Rect& r = rects[std::min(k, rects.size() - 1)];
      const Eigen::Vector3d w = r.origin + unit(rng) * r.u + unit(rng) * r.v;
      Eigen::Vector3d local = inverse * w;
      if (local.norm() > 10.0) continue;
      local += noise * gauss(rng) * local.normalized();  // along the ray, like range noise
      scan.push_back(local);
    }
    out.scans.push_back(std::move(scan));
  }
  return out;
}

SyntheticScans garageScans(std::size_t count, double t0, double spacing, std::size_t stride) {
  namespace ms = simulation;
  const ms::Scenario scenario = ms::loadScenario(ms::scenarioPath(ms::findAssetsDir(), "garage"));
  const ms::World world = ms::loadWorld(scenario.world_file);
  const ms::RayCaster caster(world);
  const ms::SimulatedTrajectory trajectory(scenario.trajectory);
  ms::LidarSimulationOptions o;
  o.spec = ms::lidarSpec(ms::LidarModel::Avia);
  o.range_noise_sigma = scenario.range_noise_sigma;
  o.imu_from_lidar = scenario.imu_from_lidar;
  const ms::LidarSimulator lidar(caster, trajectory, o);
  SyntheticScans out;
  for (std::size_t i = 0; i < count; ++i) {
    const auto index = static_cast<std::size_t>(std::llround((t0 + i * spacing) / o.spec.frame_period));
    const ms::SimulatedScan scan = lidar.scan(index, 7);
    const geometry::Pose3 end = lidar.worldFromLidar(scan.t_end);
    const geometry::Pose3 end_inverse = end.inverse();
    std::vector<Eigen::Vector3d> points;
    for (std::size_t k = 0; k < scan.cloud.size(); k += stride) {
      points.push_back(end_inverse * (lidar.worldFromLidar(scan.t_begin + scan.cloud.time[k]) * scan.cloud.points[k]));
    }
    out.truth.push_back(end);
    out.scans.push_back(std::move(points));
  }
  return out;
}

std::vector<geometry::Pose3> perturbed(const std::vector<geometry::Pose3>& poses, double translation,
                                       double rotation_deg, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  auto direction = [&] {
    Eigen::Vector3d d(gauss(rng), gauss(rng), gauss(rng));
    return Eigen::Vector3d(d.normalized());
  };
  std::vector<geometry::Pose3> out = poses;
  for (std::size_t i = 1; i < out.size(); ++i) {
    const Eigen::Vector3d t = translation * direction();
    const Eigen::Vector3d r = rotation_deg * M_PI / 180.0 * direction();
    out[i] = geometry::makePose(geometry::rotationFromRodrigues(r) * poses[i].linear(), poses[i].translation() + t);
  }
  return out;
}

PoseErrors poseErrors(const std::vector<geometry::Pose3>& estimate, const std::vector<geometry::Pose3>& truth) {
  PoseErrors e;
  double t2 = 0.0, r2 = 0.0;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    const double t = (estimate[i].translation() - truth[i].translation()).norm();
    const double r = geometry::rotationAngle(estimate[i].linear() * truth[i].linear().transpose()) * 180.0 / M_PI;
    t2 += t * t;
    r2 += r * r;
    e.translation_max = std::max(e.translation_max, t);
  }
  e.translation_rmse = std::sqrt(t2 / truth.size());
  e.rotation_rmse_deg = std::sqrt(r2 / truth.size());
  return e;
}

}  // namespace mapstation::test
