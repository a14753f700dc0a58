#include "odometry_step.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <optional>
#include <stdexcept>
#include <type_traits>
#include <string>
#include <vector>

#include "mapstation/io/point_cloud_io.hpp"
#include "mapstation/odometry/lidar_odometry.hpp"
#include "mapstation/session/command.hpp"

namespace mapstation::pipeline {
namespace {

using odometry::LidarOdometryOptions;
using session::PoseSet;
using session::Session;

// One entry per user-settable field: reads it from JSON (with the type checked) and writes it back.
struct Field {
  const char* name;
  std::function<void(LidarOdometryOptions&, const nlohmann::json&)> read;
  std::function<nlohmann::json(const LidarOdometryOptions&)> write;
};

template <typename T>
Field field(const char* name, T LidarOdometryOptions::*member) {
  return {name,
          [name, member](LidarOdometryOptions& o, const nlohmann::json& value) {
            if constexpr (std::is_same_v<T, bool>) {
              if (!value.is_boolean()) throw std::invalid_argument(std::string("odometry option ") + name + " must be true or false");
            } else if constexpr (std::is_integral_v<T>) {
              if (!value.is_number_integer()) throw std::invalid_argument(std::string("odometry option ") + name + " must be an integer");
            } else {
              if (!value.is_number()) throw std::invalid_argument(std::string("odometry option ") + name + " must be a number");
            }
            o.*member = value.get<T>();
          },
          [member](const LidarOdometryOptions& o) { return nlohmann::json(o.*member); }};
}

const std::vector<Field>& fields() {
  static const std::vector<Field> all = {
      field("min_range", &LidarOdometryOptions::min_range),
      field("max_range", &LidarOdometryOptions::max_range),
      field("voxel_size", &LidarOdometryOptions::voxel_size),
      field("map_voxel_size", &LidarOdometryOptions::map_voxel_size),
      field("max_points_per_voxel", &LidarOdometryOptions::max_points_per_voxel),
      field("map_radius", &LidarOdometryOptions::map_radius),
      field("initial_threshold", &LidarOdometryOptions::initial_threshold),
      field("min_motion", &LidarOdometryOptions::min_motion),
      field("min_threshold", &LidarOdometryOptions::min_threshold),
      field("icp_max_iterations", &LidarOdometryOptions::icp_max_iterations),
      field("icp_convergence", &LidarOdometryOptions::icp_convergence),
      field("plane_neighbours", &LidarOdometryOptions::plane_neighbours),
      field("planarity_ratio", &LidarOdometryOptions::planarity_ratio),
      field("point_to_point_reach", &LidarOdometryOptions::point_to_point_reach),
      field("retry_from_previous_pose", &LidarOdometryOptions::retry_from_previous_pose),
      field("deskew", &LidarOdometryOptions::deskew),
      field("deskew_refinements", &LidarOdometryOptions::deskew_refinements),
      field("threads", &LidarOdometryOptions::threads),
  };
  return all;
}

LidarOdometryOptions presetNamed(const std::string& name) {
  if (name == "default") return {};
  if (name == "indoor-walking") return LidarOdometryOptions::indoorWalking();
  if (name == "outdoor-vehicle") return LidarOdometryOptions::outdoorVehicle();
  throw std::invalid_argument("odometry option preset must be default, indoor-walking or outdoor-vehicle, not '" +
                              name + "'");
}

std::string presetOf(const nlohmann::json& options) {
  if (!options.is_object() || !options.contains("preset")) return "default";
  if (!options["preset"].is_string()) throw std::invalid_argument("odometry option preset must be a string");
  return options["preset"].get<std::string>();
}

// Per-point times as offsets from the scan start: PCD/PLY give offsets already, LAS gives absolute
// GPS times; subtracting the earliest handles both.
std::vector<double> timeOffsets(const std::vector<double>& times) {
  double first = INFINITY;
  for (double t : times) {
    if (std::isfinite(t)) first = std::min(first, t);
  }
  std::vector<double> offsets(times.size());
  for (std::size_t i = 0; i < times.size(); ++i) offsets[i] = times[i] - first;  // NaN stays NaN
  return offsets;
}

// Scan end times from the session when every scan has one and they increase; otherwise one
// second per scan (the constant-velocity model only needs consistent times) and no deskew.
std::vector<double> scanTimes(const Session& s, bool& real) {
  real = !s.scans.empty();
  for (std::size_t i = 0; i < s.scans.size() && real; ++i) {
    real = std::isfinite(s.scans[i].t_end) && (i == 0 || s.scans[i].t_end > s.scans[i - 1].t_end);
  }
  std::vector<double> times(s.scans.size());
  for (std::size_t i = 0; i < times.size(); ++i) times[i] = real ? s.scans[i].t_end : static_cast<double>(i);
  return times;
}

class OdometryStep : public Step {
 public:
  OdometryStep(LidarOdometryOptions options, std::string preset) : options_(options), preset_(std::move(preset)) {}

  std::string name() const override { return "odometry"; }
  nlohmann::json options() const override { return odometryOptionsToJson(options_, preset_); }

  StepResult run(const Session& snapshot, Progress& progress) override {
    using Clock = std::chrono::steady_clock;
    const std::size_t n = snapshot.scans.size();
    if (n == 0) throw std::runtime_error("the session has no scans to run the odometry on");

    bool real_times = false;
    const std::vector<double> times = scanTimes(snapshot, real_times);
    LidarOdometryOptions run_options = options_;
    run_options.return_deskewed_points = false;  // the session keeps file paths, not clouds
    if (!real_times) run_options.deskew = false;
    // The odometry frame is the session's: the first scan's initial pose when it has one.
    const geometry::Pose3 start = snapshot.scans.front().initial.value_or(geometry::Pose3::Identity());
    odometry::LidarOdometry lidar_odometry(run_options, start);

    session::SessionPatch patch;
    auto& poses = patch.poses[PoseSet::Odometry];
    std::vector<session::PoseGraphEdge> edges;
    for (const auto& e : snapshot.edges) {
      if (e.kind != "odometry") edges.push_back(e);  // loop edges and the like stay
    }
    std::size_t failures = 0, edge_count = 0, deskewed = 0, dropped = 0;
    double read_seconds = 0.0, register_ms = 0.0, fitness_sum = 0.0;
    std::string first_failure;
    std::optional<geometry::Pose3> previous_pose;
    bool previous_ok = false;

    for (std::size_t i = 0; i < n; ++i) {
      throwIfCancelled(progress);
      const session::Scan& scan = snapshot.scans[i];
      progress.report(static_cast<double>(i) / n, "scan " + std::to_string(i + 1) + " of " + std::to_string(n));
      const auto read_start = Clock::now();
      io::ReadReport report;
      const geometry::PointCloud cloud = io::readPointCloud(snapshot.resolve(scan.file), &report);
      read_seconds += std::chrono::duration<double>(Clock::now() - read_start).count();
      dropped += report.dropped_non_finite;

      const odometry::ScanResult result =
          lidar_odometry.registerScan(cloud.points, cloud.hasTime() ? timeOffsets(cloud.time) : std::vector<double>{}, times[i]);
      register_ms += result.milliseconds;
      poses[scan.id] = result.pose;
      if (!result.ok()) {
        ++failures;
        if (first_failure.empty()) first_failure = "scan " + std::to_string(scan.id) + ": " + result.message;
      } else {
        fitness_sum += result.fitness;
        deskewed += result.deskewed ? 1 : 0;
      }
      // An edge needs a measurement at both ends: a failed scan's pose is only a prediction.
      if (previous_pose && previous_ok && result.ok() && !result.first_scan) {
        session::PoseGraphEdge edge;
        edge.from = snapshot.scans[i - 1].id;
        edge.to = scan.id;
        edge.measurement = geometry::relativePose(*previous_pose, result.pose);
        edge.information = result.information;
        edge.kind = "odometry";
        edges.push_back(edge);
        ++edge_count;
      }
      previous_pose = result.pose;
      previous_ok = result.ok();
    }
    progress.report(1.0, "odometry done");
    patch.edges = std::move(edges);

    const std::size_t registered = n - failures;
    const double mean_ms = register_ms / n;
    StepResult out;
    out.command = session::makePatchCommand("odometry", std::move(patch));
    char counts[160];
    std::snprintf(counts, sizeof counts, "%zu scans, %zu edges, %zu failed, %.1f ms per scan to register", n,
                  edge_count, failures, mean_ms);
    out.summary.text = std::string("lidar-only odometry: ") + counts + "; the IMU is not used yet" +
                       (snapshot.imu_file.empty() ? "" : ", not even this session's " + snapshot.imu_file) +
                       " (the inertial mode lands later)" +
                       (real_times ? "" : "; scan times unknown, so one second per scan and no deskew");
    if (!first_failure.empty()) out.summary.text += "; first failure: " + first_failure;
    out.summary.figures = {
        {"mode", "lidar-only"},
        {"imu_used", false},
        {"session_has_imu", !snapshot.imu_file.empty()},
        {"scans", n},
        {"registered", registered},
        {"failures", failures},
        {"edges", edge_count},
        {"mean_ms_per_scan", mean_ms},
        {"mean_fitness", registered ? fitness_sum / registered : 0.0},
        {"deskewed_scans", deskewed},
        {"scan_times_known", real_times},
        {"dropped_non_finite_points", dropped},
    };
    out.summary.timings = {{"read scans", read_seconds}, {"registration", register_ms / 1000.0}};
    return out;
  }

 private:
  LidarOdometryOptions options_;
  std::string preset_;
};

}  // namespace

LidarOdometryOptions odometryOptionsFromJson(const nlohmann::json& options) {
  if (!options.is_null() && !options.is_object()) throw std::invalid_argument("odometry options must be a JSON object");
  LidarOdometryOptions o = presetNamed(presetOf(options));
  if (options.is_object()) {
    for (const auto& [key, value] : options.items()) {
      if (key == "preset") continue;
      const auto& all = fields();
      const auto it = std::find_if(all.begin(), all.end(), [&](const Field& f) { return key == f.name; });
      if (it == all.end()) throw std::invalid_argument("unknown odometry option '" + key + "'");
      it->read(o, value);
    }
  }
  if (const std::string problem = o.validate(); !problem.empty()) {
    throw std::invalid_argument("odometry options: " + problem);
  }
  return o;
}

nlohmann::json odometryOptionsToJson(const LidarOdometryOptions& options, const std::string& preset) {
  nlohmann::json json = nlohmann::json::object();
  json["preset"] = preset;
  for (const Field& f : fields()) json[f.name] = f.write(options);
  return json;
}

std::unique_ptr<Step> makeOdometryStep(const nlohmann::json& options) {
  return std::make_unique<OdometryStep>(odometryOptionsFromJson(options), presetOf(options));
}

}  // namespace mapstation::pipeline
