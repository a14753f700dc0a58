#include "mapstation/simulation/scenario.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>

#include "json_object.hpp"
#include "mapstation/io/error.hpp"

#ifndef MAPSTATION_ASSETS_DIR
#define MAPSTATION_ASSETS_DIR ""
#endif

namespace mapstation::simulation {
namespace {

using detail::JsonObject;

constexpr double kDegToRad = M_PI / 180.0;

FloorBumps readBumps(JsonObject bumps) {
  FloorBumps b;
  b.roll_amplitude_deg = bumps.number("roll_amplitude_deg", b.roll_amplitude_deg);
  b.pitch_amplitude_deg = bumps.number("pitch_amplitude_deg", b.pitch_amplitude_deg);
  b.height_amplitude = bumps.number("height_amplitude", b.height_amplitude);
  for (auto [key, target] : {std::pair{"roll_wavelengths", &b.roll_wavelengths},
                             std::pair{"pitch_wavelengths", &b.pitch_wavelengths},
                             std::pair{"height_wavelengths", &b.height_wavelengths}}) {
    if (!bumps.has(key)) continue;
    *target = bumps.vector2(key);
    if (target->minCoeff() <= 0.0) bumps.failKey(key, "wavelengths must be positive");
  }
  bumps.rejectUnknownKeys();
  return b;
}

void readTrajectory(JsonObject t, Scenario& scenario) {
  TrajectoryOptions& o = scenario.trajectory;
  const auto& waypoints = t.array("waypoints");
  for (std::size_t i = 0; i < waypoints.size(); ++i) {
    o.path.waypoints.push_back(detail::numberArray(waypoints[i], 2, t.childWhere("waypoints", i), t.file()));
  }
  o.path.corner_radius = t.positive("corner_radius", o.path.corner_radius);
  o.path.control_spacing = t.positive("control_spacing", o.path.control_spacing);
  o.speed = t.positive("speed", o.speed);
  o.height = t.number("height", o.height);
  o.still_time = t.nonNegative("still_time", o.still_time);
  o.accel_time = t.positive("accel_time", o.accel_time);
  scenario.clearance = t.nonNegative("clearance", scenario.clearance);
  if (t.has("floor_bumps")) o.bumps = readBumps(t.object("floor_bumps"));
  t.rejectUnknownKeys();
  if (const auto why = o.validate(); !why.empty()) t.fail(why);
}

void readImu(JsonObject imu, Scenario& scenario) {
  ImuNoise& n = scenario.imu_noise;
  n.gyro_noise_density = imu.nonNegative("gyro_noise_density", 0.0);
  n.accel_noise_density = imu.nonNegative("accel_noise_density", 0.0);
  n.gyro_bias_random_walk = imu.nonNegative("gyro_bias_random_walk", 0.0);
  n.accel_bias_random_walk = imu.nonNegative("accel_bias_random_walk", 0.0);
  n.gyro_bias_initial_sigma = imu.nonNegative("gyro_bias_initial_sigma", 0.0);
  n.accel_bias_initial_sigma = imu.nonNegative("accel_bias_initial_sigma", 0.0);
  scenario.gravity = imu.positive("gravity", geometry::kStandardGravity);
  imu.rejectUnknownKeys();
}

geometry::Pose3 readExtrinsic(JsonObject e) {
  const Eigen::Vector3d t = e.vector3("translation", Eigen::Vector3d::Zero());
  const Eigen::Vector3d rpy = e.vector3("rotation_deg", Eigen::Vector3d::Zero()) * kDegToRad;
  e.rejectUnknownKeys();
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  return geometry::makePose(R, t);
}

}  // namespace

Scenario loadScenario(const std::filesystem::path& file) {
  const nlohmann::json json = detail::parseJsonFile(file);
  JsonObject root(json, "", file);
  Scenario scenario;
  scenario.file = file;
  if (root.has("format") && root.string("format") != "mapstation-scenario") {
    root.failKey("format", "expected \"mapstation-scenario\"");
  }
  if (root.has("version")) root.integer("version", 1, 1);
  scenario.name = root.string("name");
  scenario.description = root.string("description", "");
  const std::filesystem::path world = root.string("world");
  scenario.world_file = world.is_absolute() ? world : file.parent_path() / world;
  readTrajectory(root.object("trajectory"), scenario);
  if (root.has("imu")) readImu(root.object("imu"), scenario);
  if (root.has("lidar")) {
    JsonObject lidar = root.object("lidar");
    scenario.range_noise_sigma = lidar.nonNegative("range_noise_sigma", scenario.range_noise_sigma);
    lidar.rejectUnknownKeys();
  }
  if (root.has("extrinsic_imu_lidar")) scenario.imu_from_lidar = readExtrinsic(root.object("extrinsic_imu_lidar"));
  if (root.has("step_settings")) {
    const nlohmann::json& steps = root.raw("step_settings");
    if (!steps.is_object()) root.failKey("step_settings", "expected an object keyed by step name");
    for (const auto& [step, value] : steps.items()) {
      if (!value.is_object()) root.failKey("step_settings", "'" + step + "' must be an object of step options");
    }
    scenario.step_settings = steps;
  }
  root.rejectUnknownKeys();
  return scenario;
}

std::filesystem::path findAssetsDir(const std::filesystem::path& explicit_dir) {
  std::filesystem::path dir = explicit_dir;
  std::string origin = "--assets";
  if (dir.empty()) {
    if (const char* env = std::getenv("MAPSTATION_ASSETS"); env && *env) {
      dir = env;
      origin = "MAPSTATION_ASSETS";
    } else {
      dir = MAPSTATION_ASSETS_DIR;
      origin = "the built-in assets path";
    }
  }
  if (dir.empty() || !std::filesystem::is_directory(dir / "scenarios")) {
    io::fail(dir.empty() ? std::filesystem::path("assets") : dir,
             "no scenarios/ folder here (from " + origin + "); pass --assets DIR or set MAPSTATION_ASSETS");
  }
  return dir;
}

std::filesystem::path scenarioPath(const std::filesystem::path& assets_dir, const std::string& name_or_file) {
  const std::filesystem::path given(name_or_file);
  if (given.extension() == ".json") {
    if (!std::filesystem::is_regular_file(given)) io::fail(given, "scenario file not found");
    return given;
  }
  const auto file = assets_dir / "scenarios" / (name_or_file + ".json");
  if (!std::filesystem::is_regular_file(file)) {
    std::string known;
    for (const auto& name : scenarioNames(assets_dir)) known += (known.empty() ? "" : ", ") + name;
    io::fail(file, "unknown scenario \"" + name_or_file + "\" (known: " + known + ")");
  }
  return file;
}

std::vector<std::string> scenarioNames(const std::filesystem::path& assets_dir) {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(assets_dir / "scenarios", ec)) {
    if (entry.path().extension() == ".json") names.push_back(entry.path().stem().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

ClearanceReport measureClearance(const World& world, const SimulatedTrajectory& trajectory, double step) {
  ClearanceReport report;
  report.min_clearance = std::numeric_limits<double>::infinity();
  const ClosedPath& path = trajectory.path();
  const auto samples = static_cast<std::size_t>(std::ceil(path.length() / step));
  for (std::size_t i = 0; i < samples; ++i) {
    const double s = static_cast<double>(i) * path.length() / static_cast<double>(samples);
    const Eigen::Vector2d xy = path.at(s).position;
    std::size_t nearest = 0;
    const double d = world.clearance({xy.x(), xy.y(), trajectory.options().height}, &nearest);
    if (d < report.min_clearance) {
      report.min_clearance = d;
      report.at_distance = s;
      report.nearest = world.primitives[nearest].label;
    }
  }
  return report;
}

}  // namespace mapstation::simulation
