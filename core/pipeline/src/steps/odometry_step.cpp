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

#include "mapstation/io/imu_io.hpp"
#include "mapstation/io/point_cloud_io.hpp"
#include "mapstation/io/trajectory_io.hpp"
#include "mapstation/odometry/lidar_inertial_odometry.hpp"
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
      field("scan_to_scan_retry", &LidarOdometryOptions::scan_to_scan_retry),
      field("degeneracy_ratio", &LidarOdometryOptions::degeneracy_ratio),
      field("max_prediction_interval", &LidarOdometryOptions::max_prediction_interval),
      field("deskew", &LidarOdometryOptions::deskew),
      field("deskew_refinements", &LidarOdometryOptions::deskew_refinements),
      field("threads", &LidarOdometryOptions::threads),
  };
  return all;
}

// The drift model of the edges, as flat "drift_*" keys.
struct DriftField {
  const char* name;
  double session::OdometryDriftModel::*member;
};

const std::vector<DriftField>& driftFields() {
  using D = session::OdometryDriftModel;
  static const std::vector<DriftField> all = {
      {"drift_translation_per_metre", &D::translation_per_metre},
      {"drift_rotation_per_metre", &D::rotation_per_metre},
      {"drift_rotation_per_radian", &D::rotation_per_radian},
      {"drift_translation_floor", &D::translation_floor},
      {"drift_rotation_floor", &D::rotation_floor},
  };
  return all;
}

// True when `key` is a drift field (then read into `drift`).
bool readDriftField(const std::string& key, const nlohmann::json& value, session::OdometryDriftModel& drift) {
  const auto& all = driftFields();
  const auto it = std::find_if(all.begin(), all.end(), [&](const DriftField& f) { return key == f.name; });
  if (it == all.end()) return false;
  if (!value.is_number()) throw std::invalid_argument("odometry option " + key + " must be a number");
  drift.*(it->member) = value.get<double>();
  return true;
}

// The "lio" object: fields of LioOptions that have no LiDAR-only counterpart.
struct LioField {
  const char* name;
  double odometry::LioOptions::*number = nullptr;
  int odometry::LioOptions::*integer = nullptr;
  double odometry::ImuNoiseDensities::*noise = nullptr;
  double odometry::ImuInitializerOptions::*init = nullptr;

  double* target(odometry::LioOptions& o) const {
    if (number) return &(o.*number);
    if (noise) return &(o.imu_noise.*noise);
    if (init) return &(o.init.*init);
    return nullptr;
  }
};

const std::vector<LioField>& lioFields() {
  using L = odometry::LioOptions;
  using N = odometry::ImuNoiseDensities;
  static const std::vector<LioField> all = {
      {"max_iterations", nullptr, &L::max_iterations},
      {"convergence", &L::convergence},
      {"max_correspondence_distance", &L::max_correspondence_distance},
      {"reassociation_distance", &L::reassociation_distance},
      {"point_sigma", &L::point_sigma},
      {"kernel_scale", &L::kernel_scale},
      {"max_imu_gap", &L::max_imu_gap},
      {"gyro_noise", nullptr, nullptr, &N::gyro_noise},
      {"accel_noise", nullptr, nullptr, &N::accel_noise},
      {"gyro_bias_walk", nullptr, nullptr, &N::gyro_bias_walk},
      {"accel_bias_walk", nullptr, nullptr, &N::accel_bias_walk},
      {"init_window", nullptr, nullptr, nullptr, &odometry::ImuInitializerOptions::window},
  };
  return all;
}

void readLioObject(const nlohmann::json& lio, odometry::LioOptions& o) {
  if (!lio.is_object()) throw std::invalid_argument("odometry option lio must be an object");
  for (const auto& [key, value] : lio.items()) {
    const auto& all = lioFields();
    const auto it = std::find_if(all.begin(), all.end(), [&](const LioField& f) { return key == f.name; });
    if (it == all.end()) throw std::invalid_argument("unknown odometry option 'lio." + key + "'");
    if (it->integer) {
      if (!value.is_number_integer()) throw std::invalid_argument("odometry option lio." + key + " must be an integer");
      o.*(it->integer) = value.get<int>();
    } else {
      if (!value.is_number()) throw std::invalid_argument("odometry option lio." + key + " must be a number");
      *it->target(o) = value.get<double>();
    }
  }
}

nlohmann::json lioObject(const odometry::LioOptions& o) {
  nlohmann::json json = nlohmann::json::object();
  odometry::LioOptions copy = o;
  for (const LioField& f : lioFields()) json[f.name] = f.integer ? nlohmann::json(o.*(f.integer)) : nlohmann::json(*f.target(copy));
  return json;
}

const char* modeName(OdometryMode mode) {
  switch (mode) {
    case OdometryMode::Auto: return "auto";
    case OdometryMode::Lio: return "lio";
    case OdometryMode::LidarOnly: return "lidar-only";
  }
  return "auto";
}

OdometryMode modeOf(const nlohmann::json& options) {
  if (!options.is_object() || !options.contains("mode")) return OdometryMode::Auto;
  const nlohmann::json& m = options["mode"];
  if (m.is_string()) {
    for (OdometryMode mode : {OdometryMode::Auto, OdometryMode::Lio, OdometryMode::LidarOnly}) {
      if (m.get<std::string>() == modeName(mode)) return mode;
    }
  }
  throw std::invalid_argument("odometry option mode must be \"auto\", \"lio\" or \"lidar-only\"");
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

// Mean of per-scan figures and the edges between consecutive good scans, shared by both modes.
struct RunTally {
  std::size_t failures = 0, edges = 0, deskewed = 0, dropped = 0, imu_gaps = 0, without_times = 0;
  double read_seconds = 0.0, register_ms = 0.0, fitness_sum = 0.0;
  std::string first_failure, first_warning;
  // Per-scan quality, in session order: the share of the scan's points matched to the map (0 for
  // a failed scan) and the directions the scan left unconstrained.
  std::vector<double> fitness;
  std::vector<int> degenerate;
  std::size_t degenerate_scans = 0;
};

// Scans whose fitness falls below this are named in the summary: most of their points found no
// map surface, so the pose rests on a minority of the scan.
constexpr double kLowFitness = 0.5;

std::string qualitySentence(const RunTally& tally, const std::vector<session::Scan>& scans) {
  std::vector<std::size_t> low;
  for (std::size_t i = 1; i < tally.fitness.size(); ++i) {
    if (tally.fitness[i] < kLowFitness) low.push_back(i);
  }
  std::sort(low.begin(), low.end(), [&](std::size_t a, std::size_t b) { return tally.fitness[a] < tally.fitness[b]; });
  std::vector<double> sorted(tally.fitness.begin() + (tally.fitness.empty() ? 0 : 1), tally.fitness.end());
  std::sort(sorted.begin(), sorted.end());
  char text[200];
  std::snprintf(text, sizeof text, "quality: median fitness %.2f, %zu scans below %.1f", sorted.empty() ? 0.0 : sorted[sorted.size() / 2],
                low.size(), kLowFitness);
  std::string out = text;
  for (std::size_t k = 0; k < std::min<std::size_t>(3, low.size()); ++k) {
    std::snprintf(text, sizeof text, "%s scan %lld (%.2f)", k == 0 ? " (worst:" : ",",
                  static_cast<long long>(scans[low[k]].id), tally.fitness[low[k]]);
    out += text;
  }
  if (!low.empty()) out += ")";
  out += ", " + std::to_string(tally.degenerate_scans) + " scans with unconstrained directions (kept on the motion model)";
  return out;
}

class OdometryStep : public Step {
 public:
  explicit OdometryStep(OdometryStepOptions options) : options_(std::move(options)) {}

  std::string name() const override { return "odometry"; }
  nlohmann::json options() const override { return odometryStepOptionsToJson(options_); }

  StepResult run(const Session& snapshot, Progress& progress) override {
    using Clock = std::chrono::steady_clock;
    const std::size_t n = snapshot.scans.size();
    if (n == 0) throw std::runtime_error("the session has no scans to run the odometry on");

    bool real_times = false;
    const std::vector<double> times = scanTimes(snapshot, real_times);
    const bool has_imu = !snapshot.imu_file.empty();
    std::string mode_note;
    bool use_lio = options_.mode == OdometryMode::Lio || (options_.mode == OdometryMode::Auto && has_imu);
    if (options_.mode == OdometryMode::Lio && !has_imu) {
      throw std::runtime_error("odometry mode \"lio\" needs an IMU, but the session has no imu_file");
    }
    if (use_lio && !real_times) {
      if (options_.mode == OdometryMode::Lio) {
        throw std::runtime_error("odometry mode \"lio\" needs the scan times (t_end of every scan, increasing) to "
                                 "match scans with " + snapshot.imu_file);
      }
      use_lio = false;
      mode_note = "; the IMU is not used because the scan times are unknown";
    }

    // Inputs of the LIO: the IMU stream (IoError naming the file on bad input), the extrinsic and
    // gravity from the session settings, and a check that both sensors share one clock.
    geometry::ImuStream imu;
    odometry::LioOptions lio = options_.lio;
    lio.return_deskewed_points = false;  // the session keeps file paths, not clouds
    std::string extrinsic_note;
    if (use_lio) {
      imu = io::readImu(snapshot.resolve(snapshot.imu_file));
      if (imu.empty()) throw std::runtime_error(snapshot.imu_file + ": the IMU file holds no samples");
      const double first_scan = snapshot.scans.front().t_end, last_scan = snapshot.scans.back().t_end;
      if (imu.back().t < first_scan || imu.front().t > last_scan) {
        char text[300];
        std::snprintf(text, sizeof text,
                      "%s covers %.3f..%.3f s but the scans end at %.3f..%.3f s: not the same clock",
                      snapshot.imu_file.c_str(), imu.front().t, imu.back().t, first_scan, last_scan);
        throw std::runtime_error(text);
      }
      lio.imu_from_lidar = imuFromLidarSetting(snapshot.settings, &extrinsic_note);
      if (snapshot.settings.is_object() && snapshot.settings.contains("imu") && snapshot.settings["imu"].is_object() &&
          snapshot.settings["imu"].contains("gravity") && snapshot.settings["imu"]["gravity"].is_number()) {
        lio.init.gravity = snapshot.settings["imu"]["gravity"].get<double>();
      }
      if (const std::string why = lio.validate(); !why.empty()) throw std::invalid_argument("odometry options: " + why);
    }

    LidarOdometryOptions run_options = options_.lidar;
    run_options.return_deskewed_points = false;
    if (!real_times) run_options.deskew = false;
    // The odometry frame is the session's: the first scan's initial pose when it has one.
    const geometry::Pose3 start = snapshot.scans.front().initial.value_or(geometry::Pose3::Identity());
    std::optional<odometry::LidarOdometry> lidar_odometry;
    std::optional<odometry::LidarInertialOdometry> lio_odometry;
    if (use_lio) {
      lio_odometry.emplace(lio, start);
      lio_odometry->addImu(imu);  // sorted and finite: readImu checked it
    } else {
      lidar_odometry.emplace(run_options, start);
    }

    session::SessionPatch patch;
    auto& poses = patch.poses[PoseSet::Odometry];
    std::vector<session::PoseGraphEdge> edges;
    for (const auto& e : snapshot.edges) {
      if (e.kind != "odometry") edges.push_back(e);  // loop edges and the like stay
    }
    RunTally tally;
    std::optional<geometry::Pose3> previous_pose;
    bool previous_ok = false;

    for (std::size_t i = 0; i < n; ++i) {
      throwIfCancelled(progress);
      const session::Scan& scan = snapshot.scans[i];
      progress.report(static_cast<double>(i) / n, "scan " + std::to_string(i + 1) + " of " + std::to_string(n));
      const auto read_start = Clock::now();
      io::ReadReport report;
      const geometry::PointCloud cloud = io::readPointCloud(snapshot.resolve(scan.file), &report);
      tally.read_seconds += std::chrono::duration<double>(Clock::now() - read_start).count();
      tally.dropped += report.dropped_non_finite;
      const std::vector<double> point_times = cloud.hasTime() ? timeOffsets(cloud.time) : std::vector<double>{};
      tally.without_times += point_times.empty() ? 1 : 0;

      odometry::ScanResult result;
      if (lio_odometry) {
        const odometry::LioScanResult r = lio_odometry->registerScan(cloud.points, point_times, times[i]);
        tally.imu_gaps += r.imu_gap ? 1 : 0;
        if (tally.first_warning.empty() && !r.warning.empty()) {
          tally.first_warning = "scan " + std::to_string(scan.id) + ": " + r.warning;
        }
        result = r;
      } else {
        result = lidar_odometry->registerScan(cloud.points, point_times, times[i]);
      }
      tally.register_ms += result.milliseconds;
      poses[scan.id] = result.pose;
      if (!result.ok()) {
        ++tally.failures;
        if (tally.first_failure.empty()) tally.first_failure = "scan " + std::to_string(scan.id) + ": " + result.message;
        if (lio_odometry && !lio_odometry->initialized()) {
          // Without an initialized filter every later scan would fail the same way.
          throw std::runtime_error("LiDAR-inertial odometry: " + tally.first_failure);
        }
      } else {
        tally.fitness_sum += result.fitness;
        tally.deskewed += result.deskewed ? 1 : 0;
      }
      tally.fitness.push_back(result.ok() ? result.fitness : 0.0);
      tally.degenerate.push_back(result.degenerate_directions);
      tally.degenerate_scans += result.degenerate_directions > 0 ? 1 : 0;
      // An edge needs a measurement at both ends: a failed scan's pose is only a prediction.
      if (previous_pose && previous_ok && result.ok() && !result.first_scan) {
        session::PoseGraphEdge edge;
        edge.from = snapshot.scans[i - 1].id;
        edge.to = scan.id;
        edge.measurement = geometry::relativePose(*previous_pose, result.pose);
        edge.information = session::odometryInformation(edge.measurement, options_.drift);
        edge.kind = "odometry";
        edges.push_back(edge);
        ++tally.edges;
      }
      previous_pose = result.pose;
      previous_ok = result.ok();
    }
    progress.report(1.0, "odometry done");
    patch.edges = std::move(edges);

    // The IMU-rate trajectory goes beside session.json (the session schema has no place for it).
    std::string imu_rate_file;
    if (lio_odometry && !snapshot.folder.empty()) {
      io::writeTrajectory(snapshot.folder / kImuRateTrajectoryFile, lio_odometry->imuRateTrajectory(),
                          io::TrajectoryFormat::Tum);
      imu_rate_file = kImuRateTrajectoryFile;
    }

    const std::size_t registered = n - tally.failures;
    const double mean_ms = tally.register_ms / n;
    StepResult out;
    out.command = session::makePatchCommand("odometry", std::move(patch));
    char counts[160];
    std::snprintf(counts, sizeof counts, "%zu scans, %zu edges, %zu failed, %.1f ms per scan to register", n,
                  tally.edges, tally.failures, mean_ms);
    if (lio_odometry) {
      out.summary.text = std::string("lidar-inertial odometry: ") + counts + "; IMU " + snapshot.imu_file + " (" +
                         std::to_string(imu.size()) + " samples), " + lio_odometry->initialization().message;
      if (!extrinsic_note.empty()) out.summary.text += "; " + extrinsic_note;
      if (tally.imu_gaps) out.summary.text += "; " + std::to_string(tally.imu_gaps) + " scans with IMU gaps";
      if (!imu_rate_file.empty()) out.summary.text += "; IMU-rate trajectory in " + imu_rate_file;
    } else {
      out.summary.text = std::string("lidar-only odometry: ") + counts +
                         (has_imu ? "; the session's IMU " + snapshot.imu_file + " is not used" : std::string()) +
                         mode_note + (real_times ? "" : "; scan times unknown: the motion model predicts per scan, no deskew");
    }
    if (tally.without_times && real_times) {
      out.summary.text += "; " + std::to_string(tally.without_times) + " scans without per-point times were not undistorted";
    }
    out.summary.text += "; " + qualitySentence(tally, snapshot.scans);
    if (lidar_odometry) {
      char sizes[120];
      std::snprintf(sizes, sizeof sizes, "; voxels %.2f m (scan) / %.2f m (map)%s", lidar_odometry->sourceVoxelSize(),
                    lidar_odometry->mapVoxelSize(), run_options.map_voxel_size == 0.0 ? ", chosen from the data" : "");
      out.summary.text += sizes;
    }
    if (!tally.first_failure.empty()) out.summary.text += "; first failure: " + tally.first_failure;
    if (!tally.first_warning.empty()) out.summary.text += "; first warning: " + tally.first_warning;
    out.summary.figures = {
        {"mode", lio_odometry ? "lidar-inertial" : "lidar-only"},
        {"imu_used", lio_odometry.has_value()},
        {"session_has_imu", has_imu},
        {"scans", n},
        {"registered", registered},
        {"failures", tally.failures},
        {"edges", tally.edges},
        {"mean_ms_per_scan", mean_ms},
        {"mean_fitness", registered ? tally.fitness_sum / registered : 0.0},
        {"deskewed_scans", tally.deskewed},
        {"degenerate_scans", tally.degenerate_scans},
        {"scan_fitness", tally.fitness},
        {"scan_degenerate_directions", tally.degenerate},
        {"scans_without_point_times", tally.without_times},
        {"scan_times_known", real_times},
        {"dropped_non_finite_points", tally.dropped},
        {"edge_drift_model", options_.drift.summary()},
    };
    if (lidar_odometry) {
      out.summary.figures["map_voxel_size"] = lidar_odometry->mapVoxelSize();
      out.summary.figures["source_voxel_size"] = lidar_odometry->sourceVoxelSize();
    }
    if (lio_odometry) {
      const odometry::ImuInitialization& init = lio_odometry->initialization();
      out.summary.figures["imu_samples"] = imu.size();
      out.summary.figures["imu_static_start"] = init.is_static;
      out.summary.figures["imu_gap_scans"] = tally.imu_gaps;
      out.summary.figures["imu_rate_trajectory"] = imu_rate_file;  // empty: session not saved yet
      const odometry::ImuState& x = lio_odometry->state();
      out.summary.figures["final_gyro_bias"] = {x.bg.x(), x.bg.y(), x.bg.z()};
      out.summary.figures["final_accel_bias"] = {x.ba.x(), x.ba.y(), x.ba.z()};
    }
    out.summary.timings = {{"read scans", tally.read_seconds}, {"registration", tally.register_ms / 1000.0}};
    return out;
  }

 private:
  OdometryStepOptions options_;
};

}  // namespace

OdometryStepOptions odometryStepOptionsFromJson(const nlohmann::json& options) {
  if (!options.is_null() && !options.is_object()) throw std::invalid_argument("odometry options must be a JSON object");
  OdometryStepOptions out;
  out.preset = presetOf(options);
  out.mode = modeOf(options);
  LidarOdometryOptions& o = out.lidar;
  o = presetNamed(out.preset);
  if (options.is_object()) {
    for (const auto& [key, value] : options.items()) {
      if (key == "preset" || key == "mode" || key == "lio") continue;
      if (readDriftField(key, value, out.drift)) continue;
      const auto& all = fields();
      const auto it = std::find_if(all.begin(), all.end(), [&](const Field& f) { return key == f.name; });
      if (it == all.end()) throw std::invalid_argument("unknown odometry option '" + key + "'");
      it->read(o, value);
    }
  }
  if (const std::string problem = o.validate(); !problem.empty()) {
    throw std::invalid_argument("odometry options: " + problem);
  }
  if (const std::string problem = out.drift.validate(); !problem.empty()) {
    throw std::invalid_argument("odometry options: " + problem);
  }
  out.lio = odometry::LioOptions::fromLidarOptions(o);
  if (options.is_object() && options.contains("lio")) readLioObject(options["lio"], out.lio);
  if (const std::string problem = out.lio.validate(); !problem.empty()) {
    throw std::invalid_argument("odometry options: " + problem);
  }
  return out;
}

LidarOdometryOptions odometryOptionsFromJson(const nlohmann::json& options) {
  return odometryStepOptionsFromJson(options).lidar;
}

nlohmann::json odometryStepOptionsToJson(const OdometryStepOptions& options) {
  nlohmann::json json = nlohmann::json::object();
  json["preset"] = options.preset;
  json["mode"] = modeName(options.mode);
  for (const Field& f : fields()) json[f.name] = f.write(options.lidar);
  json["lio"] = lioObject(options.lio);
  for (const DriftField& f : driftFields()) json[f.name] = options.drift.*(f.member);
  return json;
}

geometry::Pose3 imuFromLidarSetting(const nlohmann::json& settings, std::string* note) {
  if (!settings.is_object() || !settings.contains("extrinsic") || settings["extrinsic"].is_null()) {
    if (note) *note = "no settings.extrinsic: the LiDAR is taken to sit at the IMU (identity extrinsic)";
    return geometry::Pose3::Identity();
  }
  const nlohmann::json& e = settings["extrinsic"];
  auto numbers = [&](const char* key, std::size_t count) {
    if (!e.is_object() || !e.contains(key) || !e[key].is_array() || e[key].size() != count) {
      throw std::invalid_argument(std::string("settings.extrinsic.") + key + " must be an array of " +
                                  std::to_string(count) + " numbers");
    }
    std::vector<double> v;
    for (const auto& x : e[key]) {
      if (!x.is_number() || !std::isfinite(x.get<double>())) {
        throw std::invalid_argument(std::string("settings.extrinsic.") + key + " must hold finite numbers");
      }
      v.push_back(x.get<double>());
    }
    return v;
  };
  const std::vector<double> t = numbers("translation", 3), q = numbers("quaternion_xyzw", 4);
  const Eigen::Quaterniond quaternion(q[3], q[0], q[1], q[2]);
  if (!(quaternion.norm() > 1e-6)) throw std::invalid_argument("settings.extrinsic.quaternion_xyzw is zero");
  if (note) note->clear();
  return geometry::poseFromQuaternion(Eigen::Vector3d(t[0], t[1], t[2]), quaternion);
}

std::unique_ptr<Step> makeOdometryStep(const nlohmann::json& options) {
  return std::make_unique<OdometryStep>(odometryStepOptionsFromJson(options));
}

}  // namespace mapstation::pipeline
