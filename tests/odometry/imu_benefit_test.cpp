// What the IMU buys, through the shipped `odometry` step: a 60 s garage drive with fast turns
// (2 m/s, 1 m corner radius: up to 137 deg/s yaw rate and 4.8 m/s^2), simulated in-process from
// the garage scenario with those two trajectory settings changed. The LIO must beat the LiDAR-only
// mode by a stated margin, and the step's threaded LiDAR-only run must give bit-identical poses to
// its serial run (the threads change who computes each block of the normal equations, never the
// order in which they are added).
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "mapstation/evaluation/absolute_error.hpp"
#include "mapstation/evaluation/alignment.hpp"
#include "mapstation/io/trajectory_io.hpp"
#include "mapstation/pipeline/progress.hpp"
#include "mapstation/session/command.hpp"
#include "mapstation/session/session.hpp"
#include "mapstation/simulation/scenario.hpp"
#include "mapstation/simulation/session_simulator.hpp"
#include "steps/odometry_step.hpp"
#include "test_data.hpp"

namespace mapstation::pipeline {
namespace {

namespace fs = std::filesystem;

class QuietProgress : public Progress {
 public:
  void report(double, const std::string&) override {}
  bool cancelled() const override { return false; }
};

constexpr double kDuration = 60.0;
constexpr double kSpeed = 2.0;         // m/s (the garage scenario walks at 1)
constexpr double kCornerRadius = 1.0;  // m (the garage scenario turns on 2.5)

// The fast-turn drive, simulated once for the whole binary (seed 1, Avia, IMU at 200 Hz).
const fs::path& fastTurnSession() {
  static const fs::path folder = [] {
    const fs::path dir = test::freshTempDir("imu_benefit_fast_turns");
    const fs::path assets = simulation::findAssetsDir();
    std::ifstream in(assets / "scenarios" / "garage.json");
    nlohmann::json scenario = nlohmann::json::parse(in);
    scenario["name"] = "garage-fast-turns";
    scenario["world"] = (assets / "worlds" / "garage.json").string();
    scenario["trajectory"]["speed"] = kSpeed;
    scenario["trajectory"]["corner_radius"] = kCornerRadius;
    const fs::path scenario_file = dir / "garage_fast_turns.json";
    std::ofstream(scenario_file) << scenario.dump(1);
    simulation::SimulationOptions o;
    o.output_dir = dir / "session";
    o.scenario = scenario_file.string();
    o.duration = kDuration;
    o.seed = 1;
    o.threads = 2;
    const simulation::SimulationResult r = simulation::simulateSession(o);
    // The drive really has fast turns (the point of the test).
    EXPECT_GT(r.limits.max_yaw_rate, 2.0) << r.summary();  // rad/s, > 115 deg/s
    return o.output_dir;
  }();
  return folder;
}

struct StepRun {
  geometry::Trajectory poses;  // T_world_lidar per scan, in the step's frame
  nlohmann::json figures;
};

// The step as `--batch S --steps odometry` runs it: the session's settings (indoor-walking
// preset) merged with `overrides`, over the first `scans` scans (0: all).
StepRun runStep(const nlohmann::json& overrides, std::size_t scans = 0) {
  session::Session s = session::loadSession(fastTurnSession());
  if (scans > 0 && scans < s.scans.size()) s.scans.resize(scans);
  nlohmann::json options = s.settings["odometry"];
  for (const auto& [key, value] : overrides.items()) options[key] = value;
  QuietProgress progress;
  const StepResult result = makeOdometryStep(options)->run(s, progress);
  result.command->apply(s);
  StepRun run;
  run.figures = result.summary.figures;
  for (const auto& scan : s.scans) {
    EXPECT_TRUE(scan.odometry.has_value()) << scan.id;
    run.poses.push_back({scan.t_end, scan.odometry.value_or(geometry::Pose3::Identity())});
  }
  return run;
}

struct Score {
  double ate_m = 0.0, max_m = 0.0, rotation_deg = 0.0;
};

// As `mapstation eval --align se3`: a rigid fit of the estimate onto the truth, then the RMSE.
Score score(const geometry::Trajectory& estimate) {
  const geometry::Trajectory truth = io::readTrajectory(fastTurnSession() / "ground_truth" / "scan_poses.tum");
  geometry::Trajectory reference(truth.begin(), truth.begin() + static_cast<std::ptrdiff_t>(estimate.size()));
  const auto alignment = evaluation::alignTrajectory(reference, estimate, evaluation::AlignmentMode::SE3);
  const auto errors = evaluation::absoluteError(reference, alignment.apply(estimate));
  return {errors.translation_m.rmse, errors.translation_m.max, errors.rotation_deg.rmse};
}

TEST(OdometryImuBenefit, LioBeatsLidarOnlyOnAFastTurningDrive) {
  const StepRun lio = runStep({{"mode", "lio"}});
  const StepRun lidar = runStep({{"mode", "lidar-only"}});
  ASSERT_EQ(lio.figures["failures"], 0);
  ASSERT_EQ(lidar.figures["failures"], 0);
  const Score with_imu = score(lio.poses), without = score(lidar.poses);
  // Measured (seed 1, `mapstation eval --align se3` of the same runs through the CLI): LIO 1.12 cm
  // RMSE / 2.6 cm max / 0.045 deg; LiDAR-only 4.67 cm / 25.4 cm / 0.58 deg (2.97 cm / 11.3 cm /
  // 0.34 deg before the ICP's sums were put in a fixed order: on these turns the LiDAR-only result
  // swings with rounding). The margin asserted: the LIO's ATE at most half the LiDAR-only's, its
  // worst scan and its rotation error at most half too, and the LIO within 2 cm on its own.
  EXPECT_LT(with_imu.ate_m, 0.5 * without.ate_m) << with_imu.ate_m << " vs " << without.ate_m;
  EXPECT_LT(with_imu.max_m, 0.5 * without.max_m) << with_imu.max_m << " vs " << without.max_m;
  EXPECT_LT(with_imu.rotation_deg, 0.5 * without.rotation_deg) << with_imu.rotation_deg << " vs " << without.rotation_deg;
  EXPECT_LT(with_imu.ate_m, 0.02);
}

// Poses compared exactly, every element of every matrix. The first 12 s (2 s still, then the first
// fast corners) keep the two LiDAR-only runs short.
void expectIdenticalPoses(const StepRun& a, const StepRun& b) {
  ASSERT_EQ(a.poses.size(), b.poses.size());
  for (std::size_t i = 0; i < a.poses.size(); ++i) {
    const Eigen::Matrix4d& x = a.poses[i].pose.matrix();
    const Eigen::Matrix4d& y = b.poses[i].pose.matrix();
    for (int k = 0; k < 16; ++k) {
      ASSERT_EQ(x(k), y(k)) << "scan " << i << " element " << k;
    }
  }
}

TEST(OdometryImuBenefit, SerialAndThreadedLidarOnlyGiveIdenticalPoses) {
  constexpr std::size_t kScans = 120;
  const StepRun serial = runStep({{"mode", "lidar-only"}, {"threads", 1}}, kScans);
  const StepRun threaded = runStep({{"mode", "lidar-only"}, {"threads", 2}}, kScans);
  const StepRun all_cores = runStep({{"mode", "lidar-only"}, {"threads", 0}}, kScans);
  expectIdenticalPoses(serial, threaded);
  expectIdenticalPoses(serial, all_cores);
}

TEST(OdometryImuBenefit, SerialAndThreadedLioGiveIdenticalPoses) {
  constexpr std::size_t kScans = 300;
  const StepRun serial = runStep({{"mode", "lio"}, {"threads", 1}}, kScans);
  const StepRun threaded = runStep({{"mode", "lio"}, {"threads", 2}}, kScans);
  expectIdenticalPoses(serial, threaded);
}

}  // namespace
}  // namespace mapstation::pipeline
