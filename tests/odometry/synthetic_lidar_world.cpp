#include "synthetic_lidar_world.hpp"

#include <cmath>
#include <limits>

namespace mapstation::test {

BoxWorld pillarRoom() {
  BoxWorld world;
  world.pillars = {{{3.0, 2.0}, 0.35}, {{-4.5, -3.0}, 0.25}, {{6.5, -4.0}, 0.5}, {{-2.0, 4.5}, 0.3}};
  return world;
}

BoxWorld pillarCorridor(double length, unsigned seed) {
  BoxWorld world;
  world.min_corner = Eigen::Vector3d(-5.0, -3.0, 0.0);
  world.max_corner = Eigen::Vector3d(length, 3.0, 3.0);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> gap(2.0, 6.0), radius(0.15, 0.4);
  for (double side : {-1.0, 1.0}) {
    for (double x = gap(rng) - 5.0; x < length; x += gap(rng)) {
      const double r = radius(rng);
      world.pillars.push_back({{x, side * (3.0 - r - 0.2)}, r});
    }
  }
  return world;
}

double castRay(const BoxWorld& world, const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  double best = std::numeric_limits<double>::infinity();
  // The room is seen from inside: per axis the wall the ray heads to.
  for (int a = 0; a < 3; ++a) {
    if (d[a] > 1e-12) best = std::min(best, (world.max_corner[a] - o[a]) / d[a]);
    if (d[a] < -1e-12) best = std::min(best, (world.min_corner[a] - o[a]) / d[a]);
  }
  // Pillars: |o_xy + t d_xy - c|^2 = r^2, the smaller positive root (seen from outside).
  const Eigen::Vector2d dxy = d.head<2>();
  const double a = dxy.squaredNorm();
  if (a < 1e-12) return best;
  for (const Pillar& pillar : world.pillars) {
    const Eigen::Vector2d m = o.head<2>() - pillar.centre;
    const double b = 2.0 * m.dot(dxy);
    const double c = m.squaredNorm() - pillar.radius * pillar.radius;
    const double disc = b * b - 4.0 * a * c;
    if (disc < 0.0) continue;
    const double t = (-b - std::sqrt(disc)) / (2.0 * a);
    if (t > 0.0) best = std::min(best, t);
  }
  return best;
}

SimulatedScan simulateScan(const BoxWorld& world, const SpinningLidar& lidar, const PoseAt& pose_at, double start_time,
                           bool moving, std::mt19937& rng) {
  SimulatedScan scan;
  const double column_dt = lidar.period / lidar.columns;
  scan.end_time = start_time + column_dt * (lidar.columns - 1);
  scan.end_pose = pose_at(scan.end_time);
  std::normal_distribution<double> noise(0.0, lidar.range_noise > 0.0 ? lidar.range_noise : 1.0);
  scan.points.reserve(static_cast<std::size_t>(lidar.rings * lidar.columns));
  for (int column = 0; column < lidar.columns; ++column) {
    const double offset = column_dt * column;
    const geometry::Pose3 pose = moving ? pose_at(start_time + offset) : scan.end_pose;
    const double azimuth = 2.0 * M_PI * column / lidar.columns;
    for (int ring = 0; ring < lidar.rings; ++ring) {
      const double elevation =
          (lidar.min_elevation_deg +
           (lidar.max_elevation_deg - lidar.min_elevation_deg) * ring / std::max(1, lidar.rings - 1)) *
          M_PI / 180.0;
      const Eigen::Vector3d local(std::cos(elevation) * std::cos(azimuth), std::cos(elevation) * std::sin(azimuth),
                                  std::sin(elevation));
      double range = castRay(world, pose.translation(), pose.linear() * local);
      if (!std::isfinite(range) || range > lidar.max_range) continue;
      if (lidar.range_noise > 0.0) range += noise(rng);
      scan.points.push_back(range * local);
      scan.times.push_back(offset);
    }
  }
  return scan;
}

geometry::Pose3 roomWalkPose(double t) {
  // Path parameter with a cosine speed ramp: tau'(t) = (1 - cos(pi t / T)) / 2 for t < T, then 1.
  constexpr double kRamp = 1.0;
  const double tau = t < kRamp ? t / 2.0 - kRamp / (2.0 * M_PI) * std::sin(M_PI * t / kRamp) : t - kRamp / 2.0;
  const Eigen::Vector3d position(-5.0 + 0.9 * tau, 2.0 * std::sin(0.35 * tau), 1.2 + 0.05 * std::sin(1.3 * tau));
  geometry::TaitBryan angles;
  angles.om = 0.03 * std::sin(0.9 * tau);  // roll sway
  angles.fi = 0.02 * std::sin(1.1 * tau);  // pitch sway
  angles.ka = 0.4 * std::sin(0.6 * tau) + 0.25 * tau;  // yaw: up to ~0.5 rad/s
  return geometry::poseFromTaitBryan(position, angles);
}

PoseError poseError(const geometry::Pose3& estimate, const geometry::Pose3& truth) {
  const geometry::Pose3 delta = geometry::relativePose(truth, estimate);
  return {delta.translation().norm(), geometry::rotationAngle(delta.linear()) * 180.0 / M_PI};
}

}  // namespace mapstation::test
