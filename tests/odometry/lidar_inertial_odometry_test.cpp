// The LiDAR-inertial odometry on short simulated garage sessions (`mapstation simulate` in-process:
// 2 s standing, then accelerating into the figure eight): ATE bounds per sensor so a regression
// fails, the IMU-rate trajectory, the map bound, and the bad-input cases (IMU gaps, time going
// backwards, scans without per-point time, a start that is not static).
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "mapstation/evaluation/absolute_error.hpp"
#include "mapstation/evaluation/alignment.hpp"
#include "mapstation/io/imu_io.hpp"
#include "mapstation/io/point_cloud_io.hpp"
#include "mapstation/io/trajectory_io.hpp"
#include "mapstation/odometry/lidar_inertial_odometry.hpp"
#include "mapstation/session/session.hpp"
#include "mapstation/simulation/session_simulator.hpp"
#include "simulated_session_run.hpp"
#include "steps/odometry_step.hpp"
#include "test_data.hpp"

namespace mapstation::odometry {
namespace {

namespace fs = std::filesystem;
using simulation::LidarModel;
using test::OdometryMode;

// One simulated session per sensor and duration for the whole test binary.
fs::path simulatedGarage(LidarModel model, double duration) {
  static std::map<std::pair<int, int>, fs::path> cache;
  const auto key = std::make_pair(static_cast<int>(model), static_cast<int>(duration * 10));
  if (const auto it = cache.find(key); it != cache.end()) return it->second;
  simulation::SimulationOptions o;
  o.output_dir = test::freshTempDir(std::string("lio_garage_") + simulation::lidarModelName(model) + "_" +
                                    std::to_string(key.second));
  o.scenario = "garage";
  o.duration = duration;
  o.sensor = model;
  o.threads = 2;
  o.overwrite = true;
  simulation::simulateSession(o);
  return cache[key] = o.output_dir;
}

LidarOdometryOptions garageOptions() { return LidarOdometryOptions::indoorWalking(); }

void expectTracks(const test::SessionRun& run, double ate_bound, const char* what) {
  EXPECT_EQ(run.failures, 0) << what << ": " << run.first_problem;
  EXPECT_LT(run.ate_rmse_m, ate_bound) << what;
  // (The rotation after a rigid fit of a nearly straight path is not meaningful: not printed.)
  std::printf("%s: %zu scans, ATE %.2f cm (max %.2f cm), end drift %.3f %% of %.1f m\n", what, run.scans,
              100.0 * run.ate_rmse_m, 100.0 * run.ate_max_m, run.end_drift_percent, run.path_length_m);
}

// 2 s still and 4 s speeding up to 1 m/s along the first straight: ~2.3 m of travel.
constexpr double kDuration = 6.0;

TEST(LidarInertialOdometry, TracksTheSimulatedGarageWithTheAvia) {
  const auto run = test::runOdometryOnSession(simulatedGarage(LidarModel::Avia, kDuration), OdometryMode::Lio,
                                              garageOptions());
  expectTracks(run, 0.01, "avia lio");  // 0.3 cm when written
  EXPECT_EQ(run.imu_gap_scans, 0);
  EXPECT_LT(run.end_drift_percent, 1.0);
  // The IMU-rate trajectory: one pose per 200 Hz sample after the first scan, as good as the scans.
  EXPECT_GT(run.imu_rate.size(), static_cast<std::size_t>(190 * (kDuration - 0.1)));
  EXPECT_LT(run.imu_rate_ate_rmse_m, 0.01);
}

TEST(LidarInertialOdometry, TracksTheSimulatedGarageWithTheMid360) {
  const auto run = test::runOdometryOnSession(simulatedGarage(LidarModel::Mid360, kDuration), OdometryMode::Lio,
                                              garageOptions());
  expectTracks(run, 0.01, "mid360 lio");  // 0.13 cm when written
}

TEST(LidarInertialOdometry, TracksTheSimulatedGarageWithTheSpinning32) {
  const auto run = test::runOdometryOnSession(simulatedGarage(LidarModel::Spinning32, 4.0), OdometryMode::Lio,
                                              garageOptions());
  expectTracks(run, 0.01, "spinning32 lio");  // 0.13 cm when written
}

TEST(LidarOdometryOnSimulatedGarage, LidarOnlyModeTracksTheAvia) {
  const auto run = test::runOdometryOnSession(simulatedGarage(LidarModel::Avia, kDuration), OdometryMode::LidarOnly,
                                              garageOptions());
  expectTracks(run, 0.015, "avia lidar-only");  // 0.5 cm when written
}

// Runs the LIO directly over a simulated session, with a hook to spoil the IMU or the scans.
struct DirectRun {
  std::vector<LioScanResult> results;
  geometry::Trajectory truth;
  double ate_m = 0.0;
};

template <typename EditImu, typename EditTimes>
DirectRun runDirect(const fs::path& folder, std::size_t first_scan, EditImu edit_imu, EditTimes edit_times) {
  const session::Session s = session::loadSession(folder);
  const geometry::Trajectory truth = io::readTrajectory(folder / "ground_truth" / "scan_poses.tum");
  LioOptions o = LioOptions::fromLidarOptions(garageOptions());
  o.imu_from_lidar = pipeline::imuFromLidarSetting(s.settings, nullptr);
  o.return_deskewed_points = false;
  geometry::ImuStream imu = io::readImu(s.resolve(s.imu_file));
  edit_imu(imu);
  LidarInertialOdometry lio(o, truth[first_scan].pose);
  lio.addImu(imu);
  DirectRun run;
  geometry::Trajectory estimate;
  for (std::size_t i = first_scan; i < s.scans.size(); ++i) {
    const geometry::PointCloud cloud = io::readPointCloud(s.resolve(s.scans[i].file));
    std::vector<double> times(cloud.time.begin(), cloud.time.end());
    edit_times(i, times);
    run.results.push_back(lio.registerScan(cloud.points, times, s.scans[i].t_end));
    estimate.push_back({s.scans[i].t_end, run.results.back().pose});
    run.truth.push_back(truth[i]);
  }
  const auto fit = evaluation::alignTrajectory(run.truth, estimate, evaluation::AlignmentMode::SE3);
  run.ate_m = evaluation::absoluteError(run.truth, fit.apply(estimate)).translation_m.rmse;
  return run;
}

const auto kKeepImu = [](geometry::ImuStream&) {};
const auto kKeepTimes = [](std::size_t, std::vector<double>&) {};

TEST(LidarInertialOdometry, StaticStartInitializesGravityAndGyroBias) {
  const DirectRun run = runDirect(simulatedGarage(LidarModel::Avia, kDuration), 0, kKeepImu, kKeepTimes);
  ASSERT_FALSE(run.results.empty());
  EXPECT_TRUE(run.results.front().first_scan);
  EXPECT_TRUE(run.results.front().warning.empty()) << run.results.front().warning;
  // Gravity points down the world z of the scenario (the first scan's true pose is the world).
  const Eigen::Vector3d g = run.results.back().state.g;
  EXPECT_NEAR(g.norm(), geometry::kStandardGravity, 0.05);
  // Standing still, the accelerometer bias (3e-2 m/s^2 per axis here) cannot be told from a tilt:
  // up to ~0.3 degrees of it stay in the gravity direction.
  EXPECT_LT(std::acos(-g.normalized().z()) * 180.0 / M_PI, 0.5);
  EXPECT_LT(run.ate_m, 0.02);
}

TEST(LidarInertialOdometry, ImuGapsAreReportedAndBridged) {
  // 0.3 s without IMU samples in the middle of the acceleration.
  const DirectRun run = runDirect(
      simulatedGarage(LidarModel::Avia, kDuration), 0,
      [](geometry::ImuStream& imu) {
        imu.erase(std::remove_if(imu.begin(), imu.end(), [](const geometry::ImuSample& s) { return s.t > 4.0 && s.t < 4.3; }),
                  imu.end());
      },
      kKeepTimes);
  int flagged = 0;
  for (const auto& r : run.results) {
    if (r.imu_gap) {
      ++flagged;
      EXPECT_NE(r.warning.find("IMU gap"), std::string::npos) << r.warning;
      EXPECT_GT(r.longest_imu_gap, 0.05);
    }
    EXPECT_TRUE(r.ok()) << r.summary();
  }
  EXPECT_GE(flagged, 3);  // the scans ending in (4.0, 4.4]
  EXPECT_LT(run.ate_m, 0.03);  // the LiDAR carries the pose over the gap
}

TEST(LidarInertialOdometry, ImuEndingBeforeTheScansIsFlagged) {
  const DirectRun run = runDirect(
      simulatedGarage(LidarModel::Avia, kDuration), 0,
      [](geometry::ImuStream& imu) {
        imu.erase(std::remove_if(imu.begin(), imu.end(), [](const geometry::ImuSample& s) { return s.t > 5.0; }), imu.end());
      },
      kKeepTimes);
  ASSERT_TRUE(run.results.back().imu_gap);
  EXPECT_NE(run.results.back().warning.find("up to the scan end"), std::string::npos) << run.results.back().warning;
}

TEST(LidarInertialOdometry, ScansWithoutPointTimesAreNotUndistortedAndSaySo) {
  const DirectRun run = runDirect(simulatedGarage(LidarModel::Avia, kDuration), 0, kKeepImu,
                                  [](std::size_t i, std::vector<double>& times) {
                                    if (i % 2) times.clear();
                                  });
  for (std::size_t k = 1; k < run.results.size(); ++k) {
    const auto& r = run.results[k];
    EXPECT_EQ(r.deskewed, k % 2 == 0) << k;
    if (k % 2) EXPECT_NE(r.warning.find("no per-point times"), std::string::npos) << r.warning;
  }
  EXPECT_LT(run.ate_m, 0.03);  // walking speed: distortion is a few centimetres at most
}

TEST(LidarInertialOdometry, AMovingStartIsReportedAndStillConverges) {
  // Start at 9.5 s, walking at 1 m/s through the first curve (~0.35 rad/s), with the IMU from
  // 9.0 s only: the initialization window turns, so gravity and bias are rough and the velocity
  // unknown (started at zero with a wide uncertainty).
  const DirectRun run = runDirect(
      simulatedGarage(LidarModel::Avia, 12.0), 94,
      [](geometry::ImuStream& imu) {
        imu.erase(std::remove_if(imu.begin(), imu.end(), [](const geometry::ImuSample& s) { return s.t < 9.0; }), imu.end());
      },
      kKeepTimes);
  ASSERT_FALSE(run.results.empty());
  EXPECT_NE(run.results.front().warning.find("not static"), std::string::npos) << run.results.front().warning;
  for (const auto& r : run.results) EXPECT_TRUE(r.ok()) << r.summary();
  EXPECT_LT(run.ate_m, 0.05);
}

TEST(LidarInertialOdometry, RefusesTimeGoingBackwards) {
  LidarInertialOdometry lio;
  geometry::ImuSample s;
  s.t = 1.0;
  s.acc = Eigen::Vector3d(0, 0, 9.8);
  lio.addImu(s);
  s.t = 0.5;
  try {
    lio.addImu(s);
    FAIL() << "a sample going back in time was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("backwards"), std::string::npos) << e.what();
  }
  s.t = 2.0;
  s.gyro.x() = NAN;
  EXPECT_THROW(lio.addImu(s), std::invalid_argument);
}

TEST(LidarInertialOdometry, RefusesScansOutOfOrderAndWithoutImu) {
  const fs::path folder = simulatedGarage(LidarModel::Avia, kDuration);
  const session::Session s = session::loadSession(folder);
  const geometry::PointCloud cloud = io::readPointCloud(s.resolve(s.scans[0].file));
  {
    LidarInertialOdometry no_imu;
    const LioScanResult r = no_imu.registerScan(cloud.points, cloud.time, s.scans[0].t_end);
    EXPECT_EQ(r.status, ScanStatus::InvalidInput);
    EXPECT_NE(r.message.find("no IMU samples"), std::string::npos) << r.message;
    EXPECT_FALSE(no_imu.initialized());
  }
  LidarInertialOdometry lio;
  lio.addImu(io::readImu(s.resolve(s.imu_file)));
  ASSERT_TRUE(lio.registerScan(cloud.points, cloud.time, s.scans[0].t_end).ok());
  const LioScanResult back = lio.registerScan(cloud.points, cloud.time, s.scans[0].t_end - 0.05);
  EXPECT_EQ(back.status, ScanStatus::InvalidInput);
  EXPECT_NE(back.message.find("does not increase"), std::string::npos) << back.message;
  const LioScanResult wrong_size = lio.registerScan(cloud.points, {0.0, 0.1}, s.scans[1].t_end);
  EXPECT_EQ(wrong_size.status, ScanStatus::InvalidInput);
  EXPECT_EQ(lio.trajectory().size(), 1u);  // neither entered the trajectory
}

TEST(LioOptions, ValidateNamesTheBadField) {
  EXPECT_TRUE(LioOptions{}.validate().empty());
  EXPECT_TRUE(LioOptions::indoorWalking().validate().empty());
  EXPECT_TRUE(LioOptions::outdoorVehicle().validate().empty());
  LioOptions o;
  o.point_sigma = 0.0;
  EXPECT_NE(o.validate().find("point_sigma"), std::string::npos);
  o = LioOptions{};
  o.imu_noise.gyro_noise = -1.0;
  EXPECT_NE(o.validate().find("gyro_noise"), std::string::npos);
  o = LioOptions{};
  o.max_iterations = 0;
  EXPECT_NE(o.validate().find("max_iterations"), std::string::npos);
  EXPECT_THROW(LidarInertialOdometry{o}, std::invalid_argument);
}

}  // namespace
}  // namespace mapstation::odometry
