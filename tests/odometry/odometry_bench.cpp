// Benchmark (not a test): both odometry modes on simulated garage sessions (simulated on first use
// into a cache folder) and the LiDAR-only mode on the BALM real keyframes. Prints the settings as
// key=value lines, then one row per run: time per scan (wall and CPU, 1 thread), real-time factor,
// peak memory, ATE, end drift.
//   odometry_bench [--duration 60] [--cache DIR] [--balm DIR] [--only SUBSTRING] [--trace]
// (--trace prints every 25th scan's error and summary, and the scan where the error passes 10 cm)
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "balm_keyframes.hpp"
#include "mapstation/simulation/scan_pattern.hpp"
#include "mapstation/simulation/session_simulator.hpp"
#include "simulated_session_run.hpp"

namespace fs = std::filesystem;
using mapstation::odometry::LidarOdometryOptions;
using mapstation::simulation::LidarModel;
using mapstation::test::OdometryMode;

namespace {

struct Row {
  std::string name;
  std::size_t scans = 0;
  double wall_ms = 0.0, cpu_ms = 0.0, rtf = 0.0, peak_mib = 0.0;
  double ate_cm = 0.0, ate_max_cm = 0.0, rot_deg = 0.0, drift_percent = 0.0;
  int failures = 0;
  std::string note;
};

double mean(const std::vector<double>& v, std::size_t skip) {
  double sum = 0.0;
  for (std::size_t i = skip; i < v.size(); ++i) sum += v[i];
  return v.size() > skip ? sum / static_cast<double>(v.size() - skip) : 0.0;
}

fs::path simulated(const fs::path& cache, LidarModel model, double duration) {
  char name[96];
  std::snprintf(name, sizeof name, "garage_%s_%.0fs", mapstation::simulation::lidarModelName(model), duration);
  const fs::path dir = cache / name;
  if (fs::exists(dir / "session.json")) return dir;
  std::fprintf(stderr, "simulating %s ...\n", dir.c_str());
  mapstation::simulation::SimulationOptions o;
  o.output_dir = dir;
  o.scenario = "garage";
  o.duration = duration;
  o.sensor = model;
  o.threads = 2;
  o.overwrite = true;
  mapstation::simulation::simulateSession(o);
  return dir;
}

bool g_trace = false;

Row sessionRow(const std::string& name, const fs::path& dir, OdometryMode mode) {
  const auto run = mapstation::test::runOdometryOnSession(dir, mode, LidarOdometryOptions::indoorWalking());
  if (g_trace) {
    for (std::size_t i = 0; i < run.position_errors_m.size(); ++i) {
      if (i % 25 == 0 || (i > 0 && run.position_errors_m[i] > 0.1 && run.position_errors_m[i - 1] <= 0.1)) {
        std::printf("  %s scan %zu: error %.3f m  %s\n", name.c_str(), i, run.position_errors_m[i], run.scan_summaries[i].c_str());
      }
    }
  }
  Row r;
  r.name = name;
  r.scans = run.scans;
  r.wall_ms = mean(run.milliseconds, 1);
  r.cpu_ms = mean(run.cpu_milliseconds, 1);
  double total = 0.0;
  for (double ms : run.milliseconds) total += ms;
  r.rtf = total > 0.0 ? run.sensor_seconds / (total / 1000.0) : 0.0;
  r.peak_mib = run.peak_rss_mib;
  r.ate_cm = 100.0 * run.ate_rmse_m;
  r.ate_max_cm = 100.0 * run.ate_max_m;
  r.rot_deg = run.rotation_rmse_deg;
  r.drift_percent = run.end_drift_percent;
  r.failures = run.failures;
  if (mode == OdometryMode::Lio) {
    char note[96];
    std::snprintf(note, sizeof note, "IMU-rate ATE %.2f cm", 100.0 * run.imu_rate_ate_rmse_m);
    r.note = note;
  }
  return r;
}

Row balmRow(const fs::path& folder) {
  Row r;
  r.name = "balm lidar-only";
  const auto data = mapstation::test::loadBalmKeyframes(folder);
  mapstation::test::resetPeakRss();
  const auto run = mapstation::test::runOdometryOnBalm(data, LidarOdometryOptions{});
  r.peak_mib = mapstation::test::peakRssMib();
  r.scans = data.scans.size();
  r.wall_ms = mean(run.milliseconds, 1);
  r.cpu_ms = mean(run.cpu_milliseconds, 1);
  double total = 0.0;
  for (double ms : run.milliseconds) total += ms;
  const double span = data.reference.back().t - data.reference.front().t;
  r.rtf = total > 0.0 ? span / (total / 1000.0) : 0.0;
  r.ate_cm = 100.0 * run.ate_se3_rmse_m;
  r.ate_max_cm = 100.0 * run.ate_max_m;
  r.rot_deg = run.rotation_rmse_deg;
  const auto& b = data.reference.back().pose;
  double length = 0.0;
  for (std::size_t i = 1; i < data.reference.size(); ++i) {
    length += (data.reference[i].pose.translation() - data.reference[i - 1].pose.translation()).norm();
  }
  const auto end_error = (b.translation() - run.estimate.back().pose.translation()).norm();
  r.drift_percent = 100.0 * end_error / length;
  r.failures = run.failures;
  r.note = "vs its LIO poses; max cm unaligned; peak includes the loaded scans";
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  double duration = 60.0;
  fs::path cache = fs::temp_directory_path() / "mapstation_odometry_bench";
  fs::path balm = MAPSTATION_BALM_DIR;
  std::string only;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--duration") && i + 1 < argc) {
      duration = std::atof(argv[++i]);
    } else if (!std::strcmp(argv[i], "--cache") && i + 1 < argc) {
      cache = argv[++i];
    } else if (!std::strcmp(argv[i], "--balm") && i + 1 < argc) {
      balm = argv[++i];
    } else if (!std::strcmp(argv[i], "--trace")) {
      g_trace = true;
    } else if (!std::strcmp(argv[i], "--only") && i + 1 < argc) {
      only = argv[++i];
    } else {
      std::fprintf(stderr, "usage: odometry_bench [--duration S] [--cache DIR] [--balm DIR] [--only SUBSTRING] [--trace]\n");
      return 2;
    }
  }
  const LidarOdometryOptions indoor = LidarOdometryOptions::indoorWalking();
  std::printf("scenario=garage\nduration_s=%.0f\ncache=%s\nbalm=%s\nthreads=1\n", duration, cache.c_str(), balm.c_str());
  std::printf("garage_preset=indoor-walking (voxel_size=%.2f map_voxel_size=%.2f max_range=%.0f)\n", indoor.voxel_size,
              indoor.map_voxel_size, indoor.max_range);
  std::printf("start=the true first pose (voxel grids in phase with the simulated world's axis-aligned walls: an "
              "optimistic ATE; the shipped step starts in its own frame, see scripts/bench_tools/odometry_step_bench.sh)\n");
  std::printf("balm_preset=default\nnote=timings on a machine shared with other builds; CPU ms is the steadier figure\n\n");

  struct Job {
    const char* name;
    LidarModel model;
    OdometryMode mode;
  };
  const Job jobs[] = {
      {"garage avia lio", LidarModel::Avia, OdometryMode::Lio},
      {"garage mid360 lio", LidarModel::Mid360, OdometryMode::Lio},
      {"garage spinning32 lio", LidarModel::Spinning32, OdometryMode::Lio},
      {"garage avia lidar-only", LidarModel::Avia, OdometryMode::LidarOnly},
  };
  std::vector<Row> rows;
  try {
    for (const Job& job : jobs) {
      if (!only.empty() && std::string(job.name).find(only) == std::string::npos) continue;
      rows.push_back(sessionRow(job.name, simulated(cache, job.model, duration), job.mode));
    }
    if ((only.empty() || std::string("balm lidar-only").find(only) != std::string::npos) && fs::exists(balm)) {
      rows.push_back(balmRow(balm));
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "odometry_bench: %s\n", e.what());
    return 1;
  }

  std::printf("%-24s %6s %9s %9s %7s %9s %8s %8s %8s %8s %5s  %s\n", "run", "scans", "wall ms", "cpu ms", "RTF",
              "peak MiB", "ATE cm", "max cm", "rot deg", "drift %", "fail", "note");
  for (const Row& r : rows) {
    std::printf("%-24s %6zu %9.2f %9.2f %7.1f %9.1f %8.2f %8.2f %8.3f %8.3f %5d  %s\n", r.name.c_str(), r.scans,
                r.wall_ms, r.cpu_ms, r.rtf, r.peak_mib, r.ate_cm, r.ate_max_cm, r.rot_deg, r.drift_percent, r.failures,
                r.note.c_str());
  }
  return 0;
}
