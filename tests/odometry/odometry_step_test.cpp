// The pipeline step "odometry" on a small session of synthetic scans written as real PCD files.
#include "steps/odometry_step.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <limits>

#include "mapstation/io/error.hpp"
#include "mapstation/io/imu_io.hpp"
#include "mapstation/io/point_cloud_io.hpp"
#include "mapstation/io/trajectory_io.hpp"
#include "mapstation/session/session.hpp"
#include "mapstation/simulation/session_simulator.hpp"
#include "mapstation/pipeline/pipeline.hpp"
#include "mapstation/pipeline/step_registry.hpp"
#include "mapstation/session/command.hpp"
#include "synthetic_lidar_world.hpp"
#include "test_data.hpp"

namespace mapstation::pipeline {
namespace {

using session::PoseSet;

// A Progress that records reports and asks to stop after `cancel_after` of them.
class RecordingProgress : public Progress {
 public:
  explicit RecordingProgress(int cancel_after = -1) : cancel_after_(cancel_after) {}
  void report(double fraction, const std::string& text) override {
    fractions.push_back(fraction);
    texts.push_back(text);
  }
  bool cancelled() const override { return cancel_after_ >= 0 && static_cast<int>(fractions.size()) >= cancel_after_; }
  std::vector<double> fractions;
  std::vector<std::string> texts;

 private:
  int cancel_after_;
};

struct WalkSession {
  session::Session session;
  std::vector<geometry::Pose3> truth;  // T_world_scan at each scan end
};

// `count` distorted sweeps of the room walk (0.1 s apart, with per-point times), each a PCD file.
WalkSession writeWalkSession(const std::string& name, int count) {
  WalkSession w;
  w.session.folder = test::freshTempDir(name);
  std::filesystem::create_directories(w.session.folder / "scans");
  test::SpinningLidar lidar;
  lidar.range_noise = 0.005;
  std::mt19937 rng(21);
  for (int k = 0; k < count; ++k) {
    const auto sweep = test::simulateScan(test::pillarRoom(), lidar, test::roomWalkPose, k * lidar.period, true, rng);
    geometry::PointCloud cloud;
    cloud.points = sweep.points;
    cloud.time = sweep.times;
    const std::string file = "scans/scan_" + std::to_string(k) + ".pcd";
    io::writePointCloud(w.session.folder / file, cloud);
    session::Scan scan;
    scan.id = 100 + k;  // ids need not be indices
    scan.file = file;
    scan.t_begin = sweep.end_time - lidar.period;
    scan.t_end = sweep.end_time;
    if (k == 0) scan.initial = sweep.end_pose;
    w.session.scans.push_back(scan);
    w.truth.push_back(sweep.end_pose);
  }
  return w;
}

nlohmann::json indoorOptions() { return {{"preset", "indoor-walking"}}; }

// What makeOdometryStep says when it refuses `options` ("accepted" when it does not).
std::string message(const nlohmann::json& options) {
  try {
    makeOdometryStep(options);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "accepted";
}

TEST(OdometryStep, SetsOdometryPosesAndConsecutiveEdges) {
  WalkSession w = writeWalkSession("odometry_step_walk", 10);
  session::LoopClosure loop;  // an existing non-odometry edge must survive the step
  session::PoseGraphEdge loop_edge;
  loop_edge.from = 100;
  loop_edge.to = 109;
  loop_edge.kind = "loop";
  w.session.edges.push_back(loop_edge);
  w.session.edges.push_back(session::PoseGraphEdge{100, 101});  // a stale odometry edge is replaced

  auto step = makeOdometryStep(indoorOptions());
  EXPECT_EQ(step->name(), "odometry");
  RecordingProgress progress;
  StepResult result = step->run(w.session, progress);
  ASSERT_NE(result.command, nullptr);
  EXPECT_EQ(result.command->label(), "odometry");
  EXPECT_EQ(progress.fractions.size(), 11u);  // one per scan, then done
  EXPECT_DOUBLE_EQ(progress.fractions.back(), 1.0);
  EXPECT_EQ(progress.texts.front(), "scan 1 of 10");

  session::Session applied = w.session;
  result.command->apply(applied);
  for (std::size_t k = 0; k < applied.scans.size(); ++k) {
    ASSERT_TRUE(applied.scans[k].odometry.has_value()) << "scan " << k;
    const auto error = test::poseError(*applied.scans[k].odometry, w.truth[k]);
    // The plumbing is under test here; the accuracy has its own tests (lidar_odometry_test).
    EXPECT_LT(error.translation, 0.02) << "scan " << k;
    EXPECT_LT(error.rotation_deg, 0.5) << "scan " << k;
  }
  std::size_t odometry_edges = 0;
  for (const auto& e : applied.edges) {
    if (e.kind == "loop") continue;
    ASSERT_EQ(e.kind, "odometry");
    ++odometry_edges;
    EXPECT_EQ(e.to, e.from + 1);
    const auto& from = *applied.findScan(e.from)->odometry;
    const auto& to = *applied.findScan(e.to)->odometry;
    EXPECT_TRUE(e.measurement.isApprox(geometry::relativePose(from, to), 1e-9));
    const Eigen::SelfAdjointEigenSolver<geometry::Matrix6d> eigen(e.information);
    EXPECT_GT(eigen.eigenvalues().minCoeff(), 0.0);
    // Weighted by the drift model, not the registration's JᵀJ: a few millimetres, not microns.
    EXPECT_TRUE(e.information.isApprox(session::odometryInformation(e.measurement, session::OdometryDriftModel{}), 1e-12));
    EXPECT_LE(eigen.eigenvalues().maxCoeff(), 1.0 / (0.001 * 0.001) + 1e-3);
  }
  EXPECT_EQ(odometry_edges, 9u);
  EXPECT_EQ(std::count_if(applied.edges.begin(), applied.edges.end(), [](const auto& e) { return e.kind == "loop"; }), 1);

  // Reverting gives back the session as it was.
  result.command->revert(applied);
  EXPECT_FALSE(applied.scans[3].odometry.has_value());
  EXPECT_EQ(applied.edges.size(), 2u);

  const auto& figures = result.summary.figures;
  EXPECT_EQ(figures["mode"], "lidar-only");
  EXPECT_EQ(figures["imu_used"], false);
  EXPECT_EQ(figures["scans"], 10);
  EXPECT_EQ(figures["failures"], 0);
  EXPECT_EQ(figures["edges"], 9);
  EXPECT_EQ(figures["edge_drift_model"], session::OdometryDriftModel{}.summary());
  EXPECT_EQ(figures["deskewed_scans"], 9);  // all but the first, which has no velocity yet
  EXPECT_GT(figures["mean_ms_per_scan"].get<double>(), 0.0);
  EXPECT_NE(result.summary.text.find("lidar-only"), std::string::npos);
  EXPECT_EQ(result.summary.text.find("IMU"), std::string::npos) << result.summary.text;  // the session has none
}

TEST(OdometryStep, RunsInAPipelineWithTheSessionsSettings) {
  WalkSession w = writeWalkSession("odometry_step_pipeline", 4);
  w.session.settings["odometry"] = {{"preset", "indoor-walking"}, {"voxel_size", 0.35}};
  StepRegistry registry(canonicalStepNames());
  registry.implement("odometry", makeOdometryStep);
  PipelineOptions options;
  options.save_after_each_step = false;
  const Pipeline pipeline(registry, options);
  session::CommandStack stack;
  RecordingProgress progress;
  const PipelineResult result = pipeline.run(w.session, stack, {"odometry"}, progress);
  ASSERT_TRUE(result.ok()) << (result.firstProblem() ? result.firstProblem()->message : "");
  EXPECT_DOUBLE_EQ(result.steps[0].options["voxel_size"].get<double>(), 0.35);  // the session's setting
  EXPECT_DOUBLE_EQ(result.steps[0].options["max_range"].get<double>(), 30.0);   // from its preset
  for (const auto& scan : w.session.scans) EXPECT_TRUE(scan.odometry.has_value());
  ASSERT_TRUE(stack.canUndo());
  EXPECT_EQ(stack.undoLabel(), "odometry");
  stack.undo(w.session);  // one step is one undo
  for (const auto& scan : w.session.scans) EXPECT_FALSE(scan.odometry.has_value());
}

TEST(OdometryStep, ForcedLidarOnlyModeLeavesTheImuAlone) {
  WalkSession w = writeWalkSession("odometry_step_imu", 3);
  w.session.imu_file = "imu.csv";  // does not even exist: lidar-only never reads it
  RecordingProgress progress;
  const StepResult result =
      makeOdometryStep({{"preset", "indoor-walking"}, {"mode", "lidar-only"}})->run(w.session, progress);
  EXPECT_NE(result.summary.text.find("the session's IMU imu.csv is not used"), std::string::npos)
      << result.summary.text;
  EXPECT_EQ(result.summary.figures["session_has_imu"], true);
  EXPECT_EQ(result.summary.figures["imu_used"], false);
  EXPECT_EQ(result.summary.figures["mode"], "lidar-only");
}

TEST(OdometryStep, AutoModeReadsTheImuAndAMissingFileIsAnIoError) {
  WalkSession w = writeWalkSession("odometry_step_imu_missing", 3);
  w.session.imu_file = "imu.csv";
  RecordingProgress progress;
  try {
    makeOdometryStep(indoorOptions())->run(w.session, progress);
    FAIL() << "a missing IMU file was not noticed";
  } catch (const io::IoError& e) {
    EXPECT_NE(std::string(e.what()).find("imu.csv"), std::string::npos) << e.what();
  }
}

TEST(OdometryStep, LioModeWithoutAnImuIsRefused) {
  WalkSession w = writeWalkSession("odometry_step_no_imu", 2);
  RecordingProgress progress;
  try {
    makeOdometryStep({{"mode", "lio"}})->run(w.session, progress);
    FAIL() << "lio mode ran without an IMU";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("needs an IMU"), std::string::npos) << e.what();
  }
}

TEST(OdometryStep, ImuOnAnotherClockIsRefused) {
  WalkSession w = writeWalkSession("odometry_step_imu_clock", 3);
  geometry::ImuStream imu;
  for (int k = 0; k < 200; ++k) {
    geometry::ImuSample s;
    s.t = 1000.0 + 0.005 * k;  // the scans end at 0.1 .. 0.3 s
    s.acc = Eigen::Vector3d(0.0, 0.0, geometry::kStandardGravity);
    imu.push_back(s);
  }
  io::writeImu(w.session.folder / "imu.csv", imu);
  w.session.imu_file = "imu.csv";
  RecordingProgress progress;
  try {
    makeOdometryStep(indoorOptions())->run(w.session, progress);
    FAIL() << "an IMU on another clock was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("not the same clock"), std::string::npos) << e.what();
  }
}

// A short simulated garage session with its IMU: the step runs the LIO, sets poses and edges, and
// writes the IMU-rate trajectory beside session.json.
TEST(OdometryStep, RunsTheLioOnASimulatedSessionWithImu) {
  simulation::SimulationOptions sim;
  sim.output_dir = test::freshTempDir("odometry_step_lio");
  sim.duration = 4.0;
  sim.threads = 2;
  sim.overwrite = true;
  simulation::simulateSession(sim);
  session::Session s = session::loadSession(sim.output_dir);
  const geometry::Trajectory truth = io::readTrajectory(sim.output_dir / "ground_truth" / "scan_poses.tum");
  RecordingProgress progress;
  const StepResult result = makeOdometryStep(s.settings["odometry"])->run(s, progress);
  const auto& figures = result.summary.figures;
  EXPECT_EQ(figures["mode"], "lidar-inertial") << result.summary.text;
  EXPECT_EQ(figures["imu_used"], true);
  EXPECT_EQ(figures["failures"], 0) << result.summary.text;
  EXPECT_EQ(figures["edges"], s.scans.size() - 1);
  EXPECT_EQ(figures["imu_static_start"], true);
  EXPECT_EQ(figures["imu_gap_scans"], 0);
  EXPECT_EQ(figures["imu_rate_trajectory"], kImuRateTrajectoryFile);
  EXPECT_NE(result.summary.text.find("static start"), std::string::npos) << result.summary.text;
  const geometry::Trajectory imu_rate = io::readTrajectory(sim.output_dir / kImuRateTrajectoryFile);
  EXPECT_GT(imu_rate.size(), 700u);  // 200 Hz over 3.9 s
  result.command->apply(s);
  // Started at the identity (no initial poses): compare motions relative to the first scan.
  const geometry::Pose3 first = *s.scans.front().odometry;
  double worst = 0.0;
  for (std::size_t i = 0; i < s.scans.size(); ++i) {
    ASSERT_TRUE(s.scans[i].odometry.has_value());
    const auto error = test::poseError(geometry::relativePose(first, *s.scans[i].odometry),
                                       geometry::relativePose(truth.front().pose, truth[i].pose));
    worst = std::max(worst, error.translation);
  }
  EXPECT_LT(worst, 0.02);
}

TEST(OdometryStep, ModeAndLioOptionsAreCheckedByName) {
  const auto step = makeOdometryStep({{"mode", "lio"}, {"lio", {{"point_sigma", 0.05}, {"max_iterations", 3}}}});
  const nlohmann::json used = step->options();
  EXPECT_EQ(used["mode"], "lio");
  EXPECT_DOUBLE_EQ(used["lio"]["point_sigma"].get<double>(), 0.05);
  EXPECT_EQ(used["lio"]["max_iterations"], 3);
  EXPECT_EQ(makeOdometryStep(used)->options(), used);
  EXPECT_NE(message({{"mode", "inertial"}}).find("mode must be"), std::string::npos);
  EXPECT_NE(message({{"lio", {{"sigma", 1.0}}}}).find("unknown odometry option 'lio.sigma'"), std::string::npos);
  EXPECT_NE(message({{"lio", {{"max_iterations", 2.5}}}}).find("lio.max_iterations must be an integer"), std::string::npos);
  EXPECT_NE(message({{"lio", {{"point_sigma", -1.0}}}}).find("point_sigma must be positive"), std::string::npos);
}

TEST(OdometryStep, DriftOptionsAreReadWrittenAndChecked) {
  const auto step = makeOdometryStep({{"drift_translation_per_metre", 0.02}, {"drift_rotation_floor", 0.004}});
  const nlohmann::json used = step->options();
  EXPECT_DOUBLE_EQ(used["drift_translation_per_metre"].get<double>(), 0.02);
  EXPECT_DOUBLE_EQ(used["drift_rotation_floor"].get<double>(), 0.004);
  EXPECT_DOUBLE_EQ(used["drift_rotation_per_metre"].get<double>(), session::OdometryDriftModel{}.rotation_per_metre);
  EXPECT_EQ(makeOdometryStep(used)->options(), used);
  const OdometryStepOptions parsed = odometryStepOptionsFromJson(used);
  EXPECT_DOUBLE_EQ(parsed.drift.translation_per_metre, 0.02);
  EXPECT_NE(message({{"drift_translation_per_metre", "1%"}}).find("drift_translation_per_metre must be a number"),
            std::string::npos);
  EXPECT_NE(message({{"drift_translation_floor", 0.0}}).find("odometry option drift_translation_floor must be positive, got 0.0"),
            std::string::npos);
  EXPECT_NE(message({{"drift_rotation_per_radian", -1.0}}).find("rotation_per_radian"), std::string::npos);
}

TEST(OdometryStep, ExtrinsicIsReadFromTheSettings) {
  nlohmann::json settings = {{"extrinsic", {{"translation", {0.1, -0.2, 0.3}}, {"quaternion_xyzw", {0.0, 0.0, 0.0, 1.0}}}}};
  std::string note = "x";
  const geometry::Pose3 T = imuFromLidarSetting(settings, &note);
  EXPECT_TRUE(T.translation().isApprox(Eigen::Vector3d(0.1, -0.2, 0.3)));
  EXPECT_TRUE(note.empty());
  imuFromLidarSetting(nlohmann::json::object(), &note);
  EXPECT_NE(note.find("identity"), std::string::npos);
  settings["extrinsic"]["translation"] = {1.0, 2.0};
  EXPECT_THROW(imuFromLidarSetting(settings, nullptr), std::invalid_argument);
}

TEST(OdometryStep, UnknownScanTimesTurnDeskewOff) {
  WalkSession w = writeWalkSession("odometry_step_no_times", 3);
  for (auto& scan : w.session.scans) scan.t_end = std::numeric_limits<double>::quiet_NaN();
  RecordingProgress progress;
  const StepResult result = makeOdometryStep(indoorOptions())->run(w.session, progress);
  EXPECT_EQ(result.summary.figures["scan_times_known"], false);
  EXPECT_EQ(result.summary.figures["deskewed_scans"], 0);
  EXPECT_EQ(result.summary.figures["failures"], 0);
  EXPECT_NE(result.summary.text.find("scan times unknown"), std::string::npos) << result.summary.text;
}

TEST(OdometryStep, AFailedScanGetsThePredictionButNoEdges) {
  WalkSession w = writeWalkSession("odometry_step_failure", 6);
  geometry::PointCloud few;
  for (int i = 0; i < 5; ++i) few.points.emplace_back(1.0 + i, 0.5, 0.2);
  io::writePointCloud(w.session.folder / "scans/scan_3.pcd", few);
  RecordingProgress progress;
  const StepResult result = makeOdometryStep(indoorOptions())->run(w.session, progress);
  EXPECT_EQ(result.summary.figures["failures"], 1);
  EXPECT_EQ(result.summary.figures["edges"], 3);  // 0-1, 1-2, 4-5: nothing into or out of scan 3
  EXPECT_NE(result.summary.text.find("first failure: scan 103"), std::string::npos) << result.summary.text;
  session::Session applied = w.session;
  result.command->apply(applied);
  EXPECT_TRUE(applied.scans[3].odometry.has_value());
  for (const auto& e : applied.edges) EXPECT_TRUE(e.from != 103 && e.to != 103);
}

TEST(OdometryStep, CancelStopsBetweenScans) {
  WalkSession w = writeWalkSession("odometry_step_cancel", 6);
  RecordingProgress progress(/*cancel_after=*/3);
  auto step = makeOdometryStep(indoorOptions());
  EXPECT_THROW(step->run(w.session, progress), Cancelled);
  EXPECT_EQ(progress.fractions.size(), 3u);  // stopped before the fourth scan was read
}

TEST(OdometryStep, MissingScanFileIsAnIoError) {
  WalkSession w = writeWalkSession("odometry_step_missing", 3);
  std::filesystem::remove(w.session.folder / "scans/scan_1.pcd");
  RecordingProgress progress;
  EXPECT_THROW(makeOdometryStep({})->run(w.session, progress), io::IoError);
}

TEST(OdometryStep, EmptySessionFails) {
  session::Session empty;
  RecordingProgress progress;
  EXPECT_THROW(makeOdometryStep({})->run(empty, progress), std::runtime_error);
}

TEST(OdometryStep, OptionsMergeOverThePresetAndBadOnesAreRefused) {
  const auto step = makeOdometryStep({{"preset", "indoor-walking"}, {"voxel_size", 0.4}, {"deskew", false}});
  const nlohmann::json used = step->options();
  EXPECT_EQ(used["preset"], "indoor-walking");
  EXPECT_DOUBLE_EQ(used["voxel_size"].get<double>(), 0.4);
  EXPECT_DOUBLE_EQ(used["max_range"].get<double>(), 30.0);  // from the preset
  EXPECT_EQ(used["deskew"], false);
  EXPECT_EQ(makeOdometryStep({})->options()["voxel_size"], odometry::LidarOdometryOptions{}.voxel_size);
  // What options() reports is accepted back unchanged.
  EXPECT_EQ(makeOdometryStep(used)->options(), used);

  EXPECT_NE(message({{"voxel_sise", 0.5}}).find("unknown odometry option 'voxel_sise'"), std::string::npos);
  EXPECT_NE(message({{"voxel_size", "big"}}).find("voxel_size must be a number"), std::string::npos);
  EXPECT_NE(message({{"threads", 1.5}}).find("threads must be an integer"), std::string::npos);
  EXPECT_NE(message({{"deskew", 1}}).find("deskew must be true or false"), std::string::npos);
  EXPECT_NE(message({{"voxel_size", -1.0}}).find("odometry option voxel_size must be >= 0, got -1.0"), std::string::npos);
  EXPECT_NE(message({{"preset", "racing"}}).find("preset must be"), std::string::npos);
  EXPECT_NE(message(nlohmann::json::array()).find("must be a JSON object"), std::string::npos);
}

}  // namespace
}  // namespace mapstation::pipeline
