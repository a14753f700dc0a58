#include "mapstation/simulation/scan_pattern.hpp"

#include <cmath>

namespace mapstation::simulation {
namespace {

constexpr double kDegToRad = M_PI / 180.0;
constexpr double kTwoPi = 2.0 * M_PI;

Eigen::Vector3d directionFromAngles(double azimuth, double elevation) {
  const double ce = std::cos(elevation);
  return {ce * std::cos(azimuth), ce * std::sin(azimuth), std::sin(elevation)};
}

// Risley-prism rosette: the beam offset is the sum of two unit circles turning in opposite
// directions at incommensurate rates (their ratio is near the golden ratio), so the petals
// never retrace each other and coverage keeps growing with integration time, as with a Livox.
void aviaRays(const LidarSpec& spec, double t_begin, std::vector<LidarRay>& rays) {
  constexpr double kPrism1Hz = 73.3;
  constexpr double kPrism2Hz = -118.6037;
  const std::size_t n = spec.raysPerFrame();
  const double dt = spec.frame_period / static_cast<double>(n);
  const double half_h = 0.5 * spec.horizontal_fov_deg * kDegToRad;
  const double half_v = 0.5 * (spec.vertical_max_deg - spec.vertical_min_deg) * kDegToRad;
  const double center_v = 0.5 * (spec.vertical_max_deg + spec.vertical_min_deg) * kDegToRad;
  for (std::size_t i = 0; i < n; ++i) {
    const double tau = static_cast<double>(i) * dt;
    const double t = t_begin + tau;
    const int laser = static_cast<int>(i % static_cast<std::size_t>(spec.channels));
    // Each laser sits at its own angle on the first prism, rotating its copy of the rosette.
    const double a = kTwoPi * kPrism1Hz * t + kTwoPi * laser / spec.channels;
    const double b = kTwoPi * kPrism2Hz * t;
    const double x = 0.5 * (std::cos(a) + std::cos(b));  // both in [-1, 1]
    const double y = 0.5 * (std::sin(a) + std::sin(b));
    rays.push_back({directionFromAngles(half_h * x, center_v + half_v * y), tau});
  }
}

// Triangle wave in [-1, 1] with period 2 pi: a mirror sweeping at constant angular speed,
// which covers the elevation range evenly (a sine would pile rays up at the limits).
double triangle(double x) { return (2.0 / M_PI) * std::asin(std::sin(x)); }

// Mid-360-like: the head turns once per frame while each laser sweeps up and down at a rate
// that is not a multiple of the frame rate, so every frame fills different gaps.
void mid360Rays(const LidarSpec& spec, double t_begin, std::vector<LidarRay>& rays) {
  constexpr double kSweepHz = 1447.3;
  const std::size_t n = spec.raysPerFrame();
  const double dt = spec.frame_period / static_cast<double>(n);
  const double turn_rate = kTwoPi / spec.frame_period;
  const double half_v = 0.5 * (spec.vertical_max_deg - spec.vertical_min_deg) * kDegToRad;
  const double center_v = 0.5 * (spec.vertical_max_deg + spec.vertical_min_deg) * kDegToRad;
  for (std::size_t i = 0; i < n; ++i) {
    const double tau = static_cast<double>(i) * dt;
    const double t = t_begin + tau;
    const int laser = static_cast<int>(i % static_cast<std::size_t>(spec.channels));
    const double azimuth = turn_rate * tau + kTwoPi * laser / spec.channels;
    const double sweep = triangle(kTwoPi * kSweepHz * t + M_PI * laser / spec.channels);
    rays.push_back({directionFromAngles(azimuth, center_v + half_v * sweep), tau});
  }
}

// Spinning: all beams fire together at each azimuth step; the frame is one full turn
// starting forward (+x) and turning counter-clockwise seen from above.
void spinningRays(const LidarSpec& spec, double t_begin, std::vector<LidarRay>& rays) {
  const std::size_t beams = static_cast<std::size_t>(spec.channels);
  const std::size_t firings = spec.raysPerFrame() / beams;
  const double dt = spec.frame_period / static_cast<double>(firings);
  const double beam_step = (spec.vertical_max_deg - spec.vertical_min_deg) / static_cast<double>(beams - 1);
  for (std::size_t f = 0; f < firings; ++f) {
    const double tau = static_cast<double>(f) * dt;
    const double azimuth = kTwoPi * static_cast<double>(f) / static_cast<double>(firings);
    for (std::size_t b = 0; b < beams; ++b) {
      const double elevation = (spec.vertical_min_deg + beam_step * static_cast<double>(b)) * kDegToRad;
      rays.push_back({directionFromAngles(azimuth, elevation), tau});
    }
  }
  (void)t_begin;  // the spinning pattern repeats every frame
}

}  // namespace

const char* lidarModelName(LidarModel model) {
  switch (model) {
    case LidarModel::Avia: return "avia";
    case LidarModel::Mid360: return "mid360";
    case LidarModel::Spinning32: return "spinning32";
  }
  return "unknown";
}

std::optional<LidarModel> lidarModelFromName(const std::string& name) {
  for (auto model : {LidarModel::Avia, LidarModel::Mid360, LidarModel::Spinning32}) {
    if (name == lidarModelName(model)) return model;
  }
  return std::nullopt;
}

std::size_t LidarSpec::raysPerFrame() const {
  return static_cast<std::size_t>(std::llround(points_per_second * frame_period));
}

LidarSpec lidarSpec(LidarModel model) {
  LidarSpec spec;
  spec.model = model;
  switch (model) {
    case LidarModel::Avia:
      // Livox Avia datasheet: 70.4 x 77.2 deg, 240k points/s, 190 m at 10 % reflectivity.
      break;
    case LidarModel::Mid360:
      // Livox Mid-360 datasheet: 360 x 59 deg (-7 to 52), 200k points/s, 0.1 m blind zone,
      // 70 m at 80 % reflectivity.
      spec.points_per_second = 200000;
      spec.min_range = 0.1;
      spec.max_range = 70.0;
      spec.horizontal_fov_deg = 360.0;
      spec.vertical_min_deg = -7.0;
      spec.vertical_max_deg = 52.0;
      spec.channels = 4;
      break;
    case LidarModel::Spinning32:
      // HDL-32E-like: 32 beams over 41.3 deg, 1800 azimuth steps per turn at 10 Hz.
      spec.points_per_second = 32 * 1800 * 10;
      spec.min_range = 1.0;
      spec.max_range = 100.0;
      spec.horizontal_fov_deg = 360.0;
      spec.vertical_min_deg = -30.67;
      spec.vertical_max_deg = 10.67;
      spec.channels = 32;
      break;
  }
  return spec;
}

void frameRays(const LidarSpec& spec, double t_begin, std::vector<LidarRay>& rays) {
  rays.clear();
  rays.reserve(spec.raysPerFrame());
  switch (spec.model) {
    case LidarModel::Avia: aviaRays(spec, t_begin, rays); break;
    case LidarModel::Mid360: mid360Rays(spec, t_begin, rays); break;
    case LidarModel::Spinning32: spinningRays(spec, t_begin, rays); break;
  }
}

}  // namespace mapstation::simulation
