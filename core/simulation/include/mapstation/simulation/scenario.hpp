#pragma once
// A scenario: which world, the path driven through it, and the sensor error figures. Scenarios
// are data files under assets/scenarios (format: assets/README.md); the assets folder is found
// from an explicit path, the MAPSTATION_ASSETS environment variable, or the source tree.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "mapstation/geometry/se3.hpp"
#include "mapstation/simulation/imu_simulator.hpp"
#include "mapstation/simulation/trajectory.hpp"
#include "mapstation/simulation/world.hpp"

namespace mapstation::simulation {

struct Scenario {
  std::string name;
  std::string description;
  std::filesystem::path file;        // the scenario file itself
  std::filesystem::path world_file;  // resolved against the scenario file's folder
  TrajectoryOptions trajectory;
  // The body must stay at least this far from every primitive along the path (metres).
  double clearance = 0.5;
  ImuNoise imu_noise;
  double gravity = geometry::kStandardGravity;
  double range_noise_sigma = 0.02;  // metres
  // The LiDAR pose in the IMU (body) frame.
  geometry::Pose3 imu_from_lidar = geometry::Pose3::Identity();
  // Step parameters an operator would choose for such a drive (e.g. the odometry preset for
  // walking indoors), copied into the session's settings by step name. Never ground truth.
  nlohmann::json step_settings = nlohmann::json::object();
};

// Throws io::IoError naming the file and the JSON location of the problem.
Scenario loadScenario(const std::filesystem::path& file);

// The assets folder: `explicit_dir` when given, else $MAPSTATION_ASSETS, else the source
// tree's assets/ (compiled in). Throws io::IoError when the chosen folder has no scenarios/.
std::filesystem::path findAssetsDir(const std::filesystem::path& explicit_dir = {});
// A scenario name ("garage") is looked up as <assets>/scenarios/<name>.json; a value ending in
// .json is taken as a path to the file.
std::filesystem::path scenarioPath(const std::filesystem::path& assets_dir, const std::string& name_or_file);
// Names of the scenarios under <assets>/scenarios, sorted.
std::vector<std::string> scenarioNames(const std::filesystem::path& assets_dir);

// The closest approach of the path (at body height) to the world's primitives over one lap.
struct ClearanceReport {
  double min_clearance = 0.0;  // metres
  double at_distance = 0.0;    // arc length where it happens
  std::string nearest;         // label of the closest primitive
};
ClearanceReport measureClearance(const World& world, const SimulatedTrajectory& trajectory, double step = 0.25);

}  // namespace mapstation::simulation
