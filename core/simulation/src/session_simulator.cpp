#include "mapstation/simulation/session_simulator.hpp"

#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <sstream>
#include <stdexcept>

#include "mapstation/io/atomic_file.hpp"
#include "mapstation/io/error.hpp"
#include "mapstation/io/imu_io.hpp"
#include "mapstation/io/point_cloud_io.hpp"
#include "mapstation/io/trajectory_io.hpp"
#include "mapstation/session/session.hpp"
#include "mapstation/simulation/drifted_odometry.hpp"
#include "mapstation/simulation/imu_simulator.hpp"
#include "mapstation/simulation/lidar_simulator.hpp"
#include "mapstation/simulation/ray_caster.hpp"
#include "mapstation/simulation/scenario.hpp"

namespace mapstation::simulation {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

std::string scanFileName(std::size_t index, ScanFileFormat format) {
  char name[64];
  std::snprintf(name, sizeof(name), "scan_%06zu.%s", index, format == ScanFileFormat::Las ? "las" : "pcd");
  return name;
}

// Refuses to mix a new session into an old one; with overwrite, clears the old scan files so
// a shorter run leaves no stale scans behind.
void prepareOutput(const SimulationOptions& options) {
  const fs::path& dir = options.output_dir;
  if (fs::exists(dir) && !fs::is_directory(dir)) io::fail(dir, "exists and is not a folder");
  if (fs::exists(dir / session::kSessionFileName)) {
    if (!options.overwrite) {
      io::fail(dir, "already holds a session (session.json); choose another folder or overwrite it (--force)");
    }
    // session.json is written last: removing the old one first means a run that fails halfway
    // never leaves a session naming scans that were replaced or removed.
    fs::remove(dir / session::kSessionFileName);
  }
  fs::create_directories(dir / "scans");
  fs::create_directories(dir / "ground_truth");
  for (const auto& entry : fs::directory_iterator(dir / "scans")) {
    const auto name = entry.path().filename().string();
    const auto ext = entry.path().extension();
    if (name.rfind("scan_", 0) == 0 && (ext == ".pcd" || ext == ".las")) fs::remove(entry.path());
  }
}

nlohmann::json poseJson(const geometry::Pose3& T) {
  const Eigen::Quaterniond q = geometry::quaternionFromRotation(T.linear());
  return {{"translation", {T.translation().x(), T.translation().y(), T.translation().z()}},
          {"quaternion_xyzw", {q.x(), q.y(), q.z(), q.w()}}};
}

// What the pipeline may know: sensor data sheet figures and the calibration, never poses.
nlohmann::json sessionSettings(const SimulationOptions& options, const Scenario& scenario, const LidarSpec& spec) {
  nlohmann::json settings = nlohmann::json::object();
  settings["simulation"] = {{"generator", "mapstation simulate"},
                            {"scenario", scenario.name},
                            {"seed", options.seed},
                            {"duration", options.duration},
                            {"sensor", lidarModelName(spec.model)},
                            {"format", options.format == ScanFileFormat::Las ? "las" : "pcd"}};
  settings["lidar"] = {{"sensor_id", lidarModelName(spec.model)},
                       {"model", lidarModelName(spec.model)},
                       {"frame_period", spec.frame_period},
                       {"points_per_second", spec.points_per_second},
                       {"min_range", spec.min_range},
                       {"max_range", spec.max_range},
                       {"range_noise_sigma", scenario.range_noise_sigma},
                       {"point_time", options.format == ScanFileFormat::Las ? "absolute" : "offset_from_t_begin"}};
  if (options.write_imu) {
    const ImuNoise& n = scenario.imu_noise;
    settings["imu"] = {{"rate", options.imu_rate},
                       {"gravity", scenario.gravity},
                       {"gyro_noise_density", n.gyro_noise_density},
                       {"accel_noise_density", n.accel_noise_density},
                       {"gyro_bias_random_walk", n.gyro_bias_random_walk},
                       {"accel_bias_random_walk", n.accel_bias_random_walk}};
  }
  nlohmann::json extrinsic = poseJson(scenario.imu_from_lidar);
  extrinsic["description"] = "T_imu_lidar: the LiDAR frame's pose in the IMU (body) frame";
  settings["extrinsic"] = extrinsic;
  for (const auto& [step, value] : scenario.step_settings.items()) settings[step] = value;
  return settings;
}

const char* kGroundTruthReadme =
    "Ground truth of a simulated MapStation session (mapstation simulate).\n"
    "Not an input of the pipeline: session.json never refers to this folder.\n"
    "\n"
    "trajectory.tum   T_world_lidar at every IMU sample time (t x y z qx qy qz qw)\n"
    "scan_poses.tum   T_world_lidar at each scan's t_end, one line per scan in scan order:\n"
    "                 the frame a LiDAR odometry reports after deskewing to the scan end\n"
    "drifted_odometry.tum  (only with --drifted-odometry) NOT ground truth: scan_poses.tum made\n"
    "                 to drift smoothly (seeded heading/tilt-rate biases, scale error), to import\n"
    "                 as an odometry with `mapstation new --odometry`\n"
    "\n"
    "World frame: the scenario's (z up, gravity along -z). The first pose is not the identity;\n"
    "align (e.g. on the first pose or by a rigid fit) before comparing with odometry.\n"
    "Body (IMU) frame: world_from_lidar = world_from_imu * T_imu_lidar, with T_imu_lidar in\n"
    "session.json settings.extrinsic.\n";

}  // namespace

std::string SimulationOptions::validate() const {
  if (output_dir.empty()) return "no output folder given";
  if (!(duration > 0.0) || duration > 24 * 3600.0) return "duration must be in (0, 86400] seconds";
  if (!(imu_rate >= 1.0 && imu_rate <= 10000.0)) return "IMU rate must be in [1, 10000] Hz";
  if (threads < 0) return "threads must not be negative";
  if (scenario.empty()) return "no scenario given";
  if (!std::isfinite(drift_scale) || drift_scale < 0.0) return "drift scale must be a finite number >= 0";
  return {};
}

std::string SimulationResult::summary() const {
  std::ostringstream out;
  out.precision(3);
  out << scenario << "/" << sensor << ": " << scans << " scans, " << points << " points, " << imu_samples
      << " IMU samples, " << limits.distance << " m travelled (lap " << path_length << " m), "
      << std::fixed << seconds_total << " s on " << threads_used << " thread(s), "
      << static_cast<double>(output_bytes) / (1024.0 * 1024.0) << " MiB";
  return out.str();
}

SimulationResult simulateSession(const SimulationOptions& options, common::Progress* progress) {
  if (const auto why = options.validate(); !why.empty()) throw std::invalid_argument(why);
  const auto start = Clock::now();

  // 1. The scenario, its world and the trajectory; refuse paths that run into obstacles.
  const fs::path assets = findAssetsDir(options.assets_dir);
  const Scenario scenario = loadScenario(scenarioPath(assets, options.scenario));
  const World world = loadWorld(scenario.world_file);
  const RayCaster caster(world);
  SimulatedTrajectory trajectory = [&] {
    try {
      return SimulatedTrajectory(scenario.trajectory);
    } catch (const std::invalid_argument& e) {
      io::fail(scenario.file, std::string("trajectory: ") + e.what());
    }
  }();
  const ClearanceReport clearance = measureClearance(world, trajectory);
  if (clearance.min_clearance < scenario.clearance) {
    std::ostringstream why;
    why << "trajectory comes within " << clearance.min_clearance << " m of \"" << clearance.nearest << "\" at "
        << clearance.at_distance << " m along the path (needs " << scenario.clearance << " m)";
    io::fail(scenario.file, why.str());
  }
  const LidarSpec spec = lidarSpec(options.sensor);
  LidarSimulationOptions lidar_options;
  lidar_options.spec = spec;
  lidar_options.range_noise_sigma = scenario.range_noise_sigma;
  lidar_options.imu_from_lidar = scenario.imu_from_lidar;
  lidar_options.absolute_point_time = options.format == ScanFileFormat::Las;
  const LidarSimulator lidar(caster, trajectory, lidar_options);
  const auto scan_count = static_cast<std::size_t>(std::floor(options.duration / spec.frame_period + 1e-9));
  if (scan_count == 0) throw std::invalid_argument("duration is shorter than one LiDAR frame");
  prepareOutput(options);

  SimulationResult result;
  result.scenario = scenario.name;
  result.sensor = lidarModelName(spec.model);
  result.path_length = trajectory.path().length();
  result.min_clearance = clearance.min_clearance;
  result.limits = measureLimits(trajectory, options.duration);
  result.seconds_setup = secondsSince(start);

  // 2. The scans, in parallel: each scan's noise is seeded by (seed, index) and each writes
  //    its own file, so the thread count changes nothing in the output.
  const int threads = options.threads > 0 ? options.threads : tbb::info::default_concurrency();
  result.threads_used = threads;
  std::vector<session::Scan> scans(scan_count);
  std::vector<std::size_t> rays(scan_count, 0), points(scan_count, 0);
  std::atomic<std::size_t> done{0};
  std::mutex progress_mutex;
  const auto scans_start = Clock::now();
  io::CloudWriteOptions write_options;
  write_options.pcd_encoding = io::PcdEncoding::Binary;
  write_options.las_point_format = 1;  // with gps_time, for the per-point time
  tbb::task_arena arena(threads);
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, scan_count, 1), [&](const tbb::blocked_range<std::size_t>& range) {
      for (std::size_t i = range.begin(); i != range.end(); ++i) {
        common::throwIfCancelled(progress);  // out of the parallel_for, which cancels the rest
        SimulatedScan simulated = lidar.scan(i, options.seed);
        const std::string relative = "scans/" + scanFileName(i, options.format);
        io::writePointCloud(options.output_dir / relative, simulated.cloud, write_options);
        session::Scan& scan = scans[i];
        scan.id = static_cast<session::ScanId>(i);
        scan.file = relative;
        scan.t_begin = simulated.t_begin;
        scan.t_end = simulated.t_end;
        scan.sensor_id = lidarModelName(spec.model);
        rays[i] = simulated.rays;
        points[i] = simulated.cloud.size();
        const std::size_t finished = ++done;
        if (progress) {
          std::lock_guard<std::mutex> lock(progress_mutex);
          progress->report(static_cast<double>(finished) / static_cast<double>(scan_count),
                           "scan " + std::to_string(finished) + "/" + std::to_string(scan_count));
        }
      }
    });
  });
  result.seconds_scans = secondsSince(scans_start);
  result.scans = scan_count;
  for (std::size_t i = 0; i < scan_count; ++i) {
    result.rays += rays[i];
    result.points += points[i];
  }

  // 3. IMU and ground truth (the IMU time grid is also the ground-truth trajectory's).
  ImuOptions imu_options;
  imu_options.rate = options.imu_rate;
  imu_options.gravity = scenario.gravity;
  imu_options.noise = scenario.imu_noise;
  const ImuSimulation imu = simulateImu(trajectory, options.duration, imu_options, options.seed);
  if (options.write_imu) {
    io::writeImu(options.output_dir / "imu.csv", imu.samples, io::ImuFormat::HdmappingCsv);
    result.imu_samples = imu.samples.size();
  }
  geometry::Trajectory truth;
  truth.reserve(imu.samples.size());
  for (const auto& sample : imu.samples) truth.push_back({sample.t, lidar.worldFromLidar(sample.t)});
  io::writeTrajectory(options.output_dir / "ground_truth" / "trajectory.tum", truth, io::TrajectoryFormat::Tum);
  geometry::Trajectory scan_truth;
  scan_truth.reserve(scan_count);
  for (const auto& scan : scans) scan_truth.push_back({scan.t_end, lidar.worldFromLidar(scan.t_end)});
  io::writeTrajectory(options.output_dir / "ground_truth" / "scan_poses.tum", scan_truth, io::TrajectoryFormat::Tum);
  if (options.write_drifted_odometry) {
    DriftedOdometryOptions drift;
    drift.seed = options.seed;
    drift.scale = options.drift_scale;
    result.drifted_odometry = "ground_truth/drifted_odometry.tum";
    io::writeTrajectory(options.output_dir / result.drifted_odometry, driftedTrajectory(scan_truth, drift),
                        io::TrajectoryFormat::Tum);
  }
  io::writeFileAtomically(options.output_dir / "ground_truth" / "README.txt", std::string(kGroundTruthReadme));

  // 4. The session itself, last, so a folder with a session.json is always complete.
  session::Session session;
  session.name = scenario.name + "-" + lidarModelName(spec.model) + "-seed" + std::to_string(options.seed);
  session.scans = std::move(scans);
  session.imu_file = options.write_imu ? "imu.csv" : "";
  session.settings = sessionSettings(options, scenario, spec);
  session::saveSession(session, options.output_dir);

  for (const auto& entry : fs::recursive_directory_iterator(options.output_dir)) {
    if (entry.is_regular_file()) result.output_bytes += entry.file_size();
  }
  result.seconds_total = secondsSince(start);
  return result;
}

}  // namespace mapstation::simulation
