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
#include "mapstation/session/point_deletions.hpp"

namespace mapstation::pipeline {
namespace {

using odometry::LidarOdometryOptions;
using session::PoseSet;
using session::Session;

const char* modeName(OdometryMode mode) {
  switch (mode) {
    case OdometryMode::Auto: return "auto";
    case OdometryMode::Lio: return "lio";
    case OdometryMode::LidarOnly: return "lidar-only";
  }
  return "auto";
}

std::optional<OdometryMode> modeFromName(const std::string& name) {
  for (OdometryMode mode : {OdometryMode::Auto, OdometryMode::Lio, OdometryMode::LidarOnly}) {
    if (name == modeName(mode)) return mode;
  }
  return std::nullopt;
}

LidarOdometryOptions presetNamed(const std::string& name) {
  if (name == "default") return {};
  if (name == "indoor-walking") return LidarOdometryOptions::indoorWalking();
  if (name == "outdoor-vehicle") return LidarOdometryOptions::outdoorVehicle();
  throw std::invalid_argument("odometry option preset must be default, indoor-walking or outdoor-vehicle, not '" +
                              name + "'");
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
      // Less the crop edits: volumes in the file's own frame, so taken out before deskew and downsampling.
      const geometry::PointCloud cloud = session::readScanCloud(snapshot, scan, &report);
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

const options::OptionTable<OdometryStepOptions>& odometryStepOptionTable() {
  using options::option;
  using options::Range;
  using O = OdometryStepOptions;
  static const options::OptionTable<O> table = [] {
    O defaults;
    defaults.lio = odometry::LioOptions::fromLidarOptions(defaults.lidar);
    options::OptionTable<O> t("odometry", defaults);
    const Range non_negative = Range::atLeast(0), positive = Range::positive();
#define MS_AT(member) [](O& o) -> auto& { return o.member; }
    t.add(options::choice("preset", "the base the other fields override", {"default", "indoor-walking", "outdoor-vehicle"}),
          MS_AT(preset));
    t.addNamed(options::choice("mode", "auto: LIO when the session has an IMU", {"auto", "lio", "lidar-only"}),
               MS_AT(mode), modeName, modeFromName);
    // LidarOdometryOptions (the preprocessing and map fields apply to the LIO too).
    t.add(option("min_range", "closer points are dropped", "m", non_negative), MS_AT(lidar.min_range));
    t.add(option("max_range", "farther points are dropped", "m", positive), MS_AT(lidar.max_range));
    t.add(option("voxel_size", "scan downsampling (0: automatic)", "m", non_negative), MS_AT(lidar.voxel_size));
    t.add(option("map_voxel_size", "local map voxels (0: automatic)", "m", non_negative), MS_AT(lidar.map_voxel_size));
    t.add(option("max_points_per_voxel", "points a map voxel keeps", "", Range::between(1, 1000)),
          MS_AT(lidar.max_points_per_voxel));
    t.add(option("map_radius", "local map radius around the sensor", "m", positive), MS_AT(lidar.map_radius));
    t.add(option("initial_threshold", "first correspondence threshold of the adaptive ICP", "m", positive),
          MS_AT(lidar.initial_threshold));
    t.add(option("min_motion", "motion below which the threshold is not adapted", "m", non_negative),
          MS_AT(lidar.min_motion));
    t.add(option("min_threshold", "least correspondence threshold", "m", positive), MS_AT(lidar.min_threshold));
    t.add(option("icp_max_iterations", "ICP iterations per scan", "", Range::atLeast(1)), MS_AT(lidar.icp_max_iterations));
    t.add(option("icp_convergence", "ICP stops when the update is below this", "", positive),
          MS_AT(lidar.icp_convergence));
    t.add(option("plane_neighbours", "map neighbours of a plane fit", "", Range::atLeast(3)),
          MS_AT(lidar.plane_neighbours));
    t.add(option("planarity_ratio", "eigenvalue ratio below which a neighbourhood is a plane", "", Range::between(0, 1)),
          MS_AT(lidar.planarity_ratio));
    t.add(option("point_to_point_reach", "point-to-point fallback reach", "map voxels", Range::between(0, 3)),
          MS_AT(lidar.point_to_point_reach));
    t.add(option("retry_from_previous_pose", "retry a failed scan from the previous pose"),
          MS_AT(lidar.retry_from_previous_pose));
    t.add(option("scan_to_scan_retry", "retry a failed scan against the previous scan"), MS_AT(lidar.scan_to_scan_retry));
    t.add(option("degeneracy_ratio", "eigenvalue ratio below which a direction is unconstrained", "",
                 Range::between(0, 1)),
          MS_AT(lidar.degeneracy_ratio));
    t.add(option("max_prediction_interval", "longest gap the constant-velocity prediction bridges", "s", non_negative),
          MS_AT(lidar.max_prediction_interval));
    t.add(option("deskew", "deskew each sweep by its per-point times"), MS_AT(lidar.deskew));
    t.add(option("deskew_refinements", "deskew passes with the refined motion", "", non_negative),
          MS_AT(lidar.deskew_refinements));
    t.add(option("threads", "worker threads (0 = all cores)", "", non_negative), MS_AT(lidar.threads));
    // The drift model of the edges (session::OdometryDriftModel; `mapstation new`'s --drift-* flags).
    t.add(option("drift_translation_per_metre", "translation drift per metre travelled", "m/m", non_negative),
          MS_AT(drift.translation_per_metre));
    t.add(option("drift_rotation_per_metre", "rotation drift per metre travelled", "rad/m", non_negative),
          MS_AT(drift.rotation_per_metre));
    t.add(option("drift_rotation_per_radian", "rotation drift per radian turned", "rad/rad", non_negative),
          MS_AT(drift.rotation_per_radian));
    t.add(option("drift_translation_floor", "least translation sigma of an edge", "m", positive),
          MS_AT(drift.translation_floor));
    t.add(option("drift_rotation_floor", "least rotation sigma of an edge", "rad", positive), MS_AT(drift.rotation_floor));
    // The "lio" object: LioOptions fields without a LiDAR-only counterpart.
    t.add(option("lio.max_iterations", "iterated EKF iterations per scan", "", Range::between(1, 100)),
          MS_AT(lio.max_iterations));
    t.add(option("lio.convergence", "the iterations stop when the update is below this", "", positive),
          MS_AT(lio.convergence));
    t.add(option("lio.max_correspondence_distance", "farthest point-to-plane match", "m", positive),
          MS_AT(lio.max_correspondence_distance));
    t.add(option("lio.reassociation_distance", "re-match when the state moved more than this", "m", non_negative),
          MS_AT(lio.reassociation_distance));
    t.add(option("lio.point_sigma", "measurement noise of a point", "m", positive), MS_AT(lio.point_sigma));
    t.add(option("lio.kernel_scale", "robust kernel scale", "sigmas", positive), MS_AT(lio.kernel_scale));
    t.add(option("lio.max_imu_gap", "longest IMU gap bridged", "s", positive), MS_AT(lio.max_imu_gap));
    t.add(option("lio.gyro_noise", "gyroscope noise density", "rad/s/sqrt(Hz)", positive), MS_AT(lio.imu_noise.gyro_noise));
    t.add(option("lio.accel_noise", "accelerometer noise density", "m/s²/sqrt(Hz)", positive),
          MS_AT(lio.imu_noise.accel_noise));
    t.add(option("lio.gyro_bias_walk", "gyroscope bias random walk", "rad/s²/sqrt(Hz)", positive),
          MS_AT(lio.imu_noise.gyro_bias_walk));
    t.add(option("lio.accel_bias_walk", "accelerometer bias random walk", "m/s³/sqrt(Hz)", positive),
          MS_AT(lio.imu_noise.accel_bias_walk));
    t.add(option("lio.init_window", "IMU initialization window", "s", positive), MS_AT(lio.init.window));
#undef MS_AT
    return t;
  }();
  return table;
}

OdometryStepOptions odometryStepOptionsFromJson(const nlohmann::json& options) {
  const auto& table = odometryStepOptionTable();
  const auto isLio = [](const options::OptionSpec& spec) { return spec.name.compare(0, 4, "lio.") == 0; };
  // The preset is the base of the LiDAR fields, and those (ranges, voxels, map) are the base of
  // the LIO's, so they are applied in that order.
  OdometryStepOptions out = table.defaults();
  table.readInto(options, out, [](const options::OptionSpec& spec) { return spec.name == "preset"; });
  out.lidar = presetNamed(out.preset);
  table.readInto(options, out, [&](const options::OptionSpec& spec) { return spec.name != "preset" && !isLio(spec); });
  if (const std::string problem = out.lidar.validate(); !problem.empty()) {
    throw std::invalid_argument("odometry options: " + problem);
  }
  if (const std::string problem = out.drift.validate(); !problem.empty()) {
    throw std::invalid_argument("odometry options: " + problem);
  }
  out.lio = odometry::LioOptions::fromLidarOptions(out.lidar);
  table.readInto(options, out, isLio);
  if (const std::string problem = out.lio.validate(); !problem.empty()) {
    throw std::invalid_argument("odometry options: " + problem);
  }
  return out;
}

LidarOdometryOptions odometryOptionsFromJson(const nlohmann::json& options) {
  return odometryStepOptionsFromJson(options).lidar;
}

nlohmann::json odometryStepOptionsToJson(const OdometryStepOptions& options) {
  return odometryStepOptionTable().write(options);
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
