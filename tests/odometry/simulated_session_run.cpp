#include "simulated_session_run.hpp"
#include "cpu_time.hpp"


#include <cmath>
#include <fstream>
#include <sstream>

#include "mapstation/evaluation/absolute_error.hpp"
#include "mapstation/evaluation/alignment.hpp"
#include "mapstation/evaluation/association.hpp"
#include "mapstation/evaluation/path_length.hpp"
#include "mapstation/io/imu_io.hpp"
#include "mapstation/io/point_cloud_io.hpp"
#include "mapstation/io/trajectory_io.hpp"
#include "mapstation/odometry/lidar_inertial_odometry.hpp"
#include "mapstation/odometry/lidar_odometry.hpp"
#include "mapstation/session/session.hpp"
#include "steps/odometry_step.hpp"

namespace mapstation::test {
namespace {

std::vector<double> offsets(const std::vector<double>& times) {
  double first = INFINITY;
  for (double t : times) first = std::min(first, t);
  std::vector<double> out(times.size());
  for (std::size_t i = 0; i < times.size(); ++i) out[i] = times[i] - first;
  return out;
}

struct Ate {
  double rmse = 0.0, max = 0.0, rotation_deg = 0.0;
};

Ate rigidAte(const geometry::Trajectory& truth, const geometry::Trajectory& estimate) {
  const auto alignment = evaluation::alignTrajectory(truth, estimate, evaluation::AlignmentMode::SE3);
  const auto errors = evaluation::absoluteError(truth, alignment.apply(estimate));
  return {errors.translation_m.rmse, errors.translation_m.max, errors.rotation_deg.rmse};
}

}  // namespace

void resetPeakRss() {
  std::ofstream clear("/proc/self/clear_refs");
  clear << "5";
}

double peakRssMib() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("VmHWM:", 0) == 0) {
      std::istringstream in(line.substr(6));
      double kib = 0.0;
      in >> kib;
      return kib / 1024.0;
    }
  }
  return 0.0;
}

SessionRun runOdometryOnSession(const std::filesystem::path& folder, OdometryMode mode,
                                const odometry::LidarOdometryOptions& lidar,
                                void (*lio_overrides)(odometry::LioOptions&)) {
  const session::Session s = session::loadSession(folder);
  const geometry::Trajectory truth = io::readTrajectory(folder / "ground_truth" / "scan_poses.tum");
  SessionRun run;
  run.scans = s.scans.size();
  if (s.scans.empty() || truth.size() != s.scans.size()) return run;
  run.sensor_seconds = s.scans.back().t_end - s.scans.front().t_begin;
  run.path_length_m = evaluation::pathLength(truth);

  odometry::LidarOdometryOptions lidar_options = lidar;
  lidar_options.return_deskewed_points = false;
  odometry::LioOptions lio = odometry::LioOptions::fromLidarOptions(lidar_options);
  if (lio_overrides) lio_overrides(lio);
  lio.imu_from_lidar = pipeline::imuFromLidarSetting(s.settings, nullptr);
  if (s.settings.contains("imu") && s.settings["imu"].contains("gravity")) {
    lio.init.gravity = s.settings["imu"]["gravity"].get<double>();
  }
  std::optional<odometry::LidarOdometry> lidar_odometry;
  std::optional<odometry::LidarInertialOdometry> lio_odometry;
  if (mode == OdometryMode::Lio) {
    lio_odometry.emplace(lio, truth.front().pose);
    lio_odometry->addImu(io::readImu(s.resolve(s.imu_file)));
  } else {
    lidar_odometry.emplace(lidar_options, truth.front().pose);
  }

  resetPeakRss();
  for (const auto& scan : s.scans) {
    const geometry::PointCloud cloud = io::readPointCloud(s.resolve(scan.file));
    const std::vector<double> times = cloud.hasTime() ? offsets(cloud.time) : std::vector<double>{};
    const double cpu_before = processCpuMilliseconds();
    odometry::ScanResult result;
    if (lio_odometry) {
      const odometry::LioScanResult r = lio_odometry->registerScan(cloud.points, times, scan.t_end);
      run.imu_gap_scans += r.imu_gap ? 1 : 0;
      if (run.first_problem.empty() && !r.warning.empty()) run.first_problem = r.warning;
      result = r;
    } else {
      result = lidar_odometry->registerScan(cloud.points, times, scan.t_end);
    }
    run.cpu_milliseconds.push_back(processCpuMilliseconds() - cpu_before);
    run.milliseconds.push_back(result.milliseconds);
    if (!result.ok()) {
      ++run.failures;
      if (run.first_problem.empty()) run.first_problem = "scan " + std::to_string(scan.id) + ": " + result.summary();
    }
    run.estimate.push_back({scan.t_end, result.pose});
    run.scan_summaries.push_back(result.summary());
  }
  run.peak_rss_mib = peakRssMib();

  for (std::size_t i = 0; i < truth.size(); ++i) {
    run.position_errors_m.push_back((truth[i].pose.translation() - run.estimate[i].pose.translation()).norm());
  }
  const Ate ate = rigidAte(truth, run.estimate);
  run.ate_rmse_m = ate.rmse;
  run.ate_max_m = ate.max;
  run.rotation_rmse_deg = ate.rotation_deg;
  run.end_drift_percent =
      100.0 * (truth.back().pose.translation() - run.estimate.back().pose.translation()).norm() / run.path_length_m;
  if (lio_odometry) {
    run.imu_rate = lio_odometry->imuRateTrajectory();
    const geometry::Trajectory dense = io::readTrajectory(folder / "ground_truth" / "trajectory.tum");
    const auto pairs = evaluation::associate(dense, run.imu_rate, evaluation::AssociationOptions{});
    run.imu_rate_ate_rmse_m = rigidAte(pairs.reference, pairs.estimate).rmse;
  }
  return run;
}

}  // namespace mapstation::test
