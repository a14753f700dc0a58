#include "mapstation/simulation/lidar_simulator.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "mapstation/simulation/random.hpp"

namespace mapstation::simulation {

std::string LidarSimulationOptions::validate() const {
  if (!(range_noise_sigma >= 0.0) || !std::isfinite(range_noise_sigma)) return "range noise must not be negative";
  if (!(pose_knot_spacing > 0.0) || pose_knot_spacing > spec.frame_period) {
    return "pose_knot_spacing must be in (0, frame period]";
  }
  if (!(spec.frame_period > 0.0) || !(spec.points_per_second > 0.0)) return "LiDAR frame period and rate must be positive";
  if (!(spec.min_range >= 0.0) || !(spec.max_range > spec.min_range)) return "LiDAR ranges must satisfy 0 <= min < max";
  if (!geometry::isValidPose(imu_from_lidar)) return "LiDAR extrinsic is not a valid pose";
  return {};
}

float intensityFor(double reflectivity, double cos_incidence) {
  const double c = std::clamp(std::abs(cos_incidence), 0.0, 1.0);
  return static_cast<float>(std::clamp(std::round(reflectivity * (0.4 + 0.6 * c)), 0.0, 255.0));
}

LidarSimulator::LidarSimulator(const RayCaster& caster, const SimulatedTrajectory& trajectory,
                               LidarSimulationOptions options)
    : caster_(caster), trajectory_(trajectory), options_(std::move(options)) {
  if (const auto why = options_.validate(); !why.empty()) throw std::invalid_argument(why);
}

geometry::Pose3 LidarSimulator::worldFromLidar(double t) const {
  return trajectory_.state(t).world_from_body * options_.imu_from_lidar;
}

SimulatedScan LidarSimulator::scan(std::size_t index, std::uint64_t seed) const {
  const LidarSpec& spec = options_.spec;
  SimulatedScan out;
  out.t_begin = static_cast<double>(index) * spec.frame_period;
  out.t_end = static_cast<double>(index + 1) * spec.frame_period;

  // Exact sensor poses at the knots, for interpolation per ray.
  const auto knots = static_cast<std::size_t>(std::ceil(spec.frame_period / options_.pose_knot_spacing - 1e-9)) + 1;
  const double knot_dt = spec.frame_period / static_cast<double>(knots - 1);
  std::vector<Eigen::Vector3d> knot_position(knots);
  std::vector<Eigen::Quaterniond> knot_rotation(knots);
  for (std::size_t j = 0; j < knots; ++j) {
    const geometry::Pose3 T = worldFromLidar(out.t_begin + knot_dt * static_cast<double>(j));
    knot_position[j] = T.translation();
    knot_rotation[j] = Eigen::Quaterniond(T.linear());
  }

  std::vector<LidarRay> rays;
  frameRays(spec, out.t_begin, rays);
  out.rays = rays.size();
  Random random(streamSeed(seed, kStreamLidar, index));
  const World& world = caster_.world();
  auto& cloud = out.cloud;
  cloud.points.reserve(rays.size());
  cloud.intensity.reserve(rays.size());
  cloud.time.reserve(rays.size());
  for (const LidarRay& lidar_ray : rays) {
    const double x = lidar_ray.time_offset / knot_dt;
    const std::size_t j = std::min(knots - 2, static_cast<std::size_t>(x));
    const double alpha = x - static_cast<double>(j);
    const Eigen::Quaterniond q = knot_rotation[j].slerp(alpha, knot_rotation[j + 1]);
    Ray ray;
    ray.origin = (1.0 - alpha) * knot_position[j] + alpha * knot_position[j + 1];
    ray.direction = (q * lidar_ray.direction).normalized();
    // One Gaussian per ray whether or not it returns, so the noise of a ray does not depend
    // on what the earlier rays hit.
    const double noise = options_.range_noise_sigma * random.gaussian();
    const auto hit = caster_.cast(ray, spec.max_range);
    if (!hit) {
      ++out.no_return;
      continue;
    }
    if (hit->distance < spec.min_range) {
      ++out.too_close;
      continue;
    }
    const double range = std::max(0.0, hit->distance + noise);
    const double reflectivity = world.surfaces[static_cast<std::size_t>(world.primitives[hit->primitive].surface)].reflectivity;
    cloud.points.push_back(range * lidar_ray.direction);
    cloud.intensity.push_back(intensityFor(reflectivity, hit->normal.dot(ray.direction)));
    cloud.time.push_back(options_.absolute_point_time ? out.t_begin + lidar_ray.time_offset : lidar_ray.time_offset);
  }
  return out;
}

}  // namespace mapstation::simulation
