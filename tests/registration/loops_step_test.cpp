// The pipeline step "loops" on a small session of simulated garage scans written as PCD files,
// and the `mapstation register` command on two of those files.
#include "steps/loops_step.hpp"

#include <gtest/gtest.h>

#include <cstdio>

#include "garage_scan.hpp"
#include "mapstation/io/point_cloud_io.hpp"
#include "mapstation/pipeline/step_registry.hpp"
#include "mapstation/registration/transform_file.hpp"
#include "mapstation/session/command.hpp"
#include "run_mapstation.hpp"
#include "test_data.hpp"

namespace mapstation::pipeline {
namespace {

namespace mt = mapstation::test;
using geometry::Pose3;

struct GarageSession {
  session::Session session;
  std::vector<Pose3> truth;
};

// Scans at 5, 6, 25, 45 and 46 s of the garage drive; the odometry poses of the late ones drift
// by 0.4 m and 2 deg (what loop closure is for).
GarageSession writeGarageSession(const std::string& name) {
  GarageSession g;
  g.session.folder = mt::freshTempDir(name);
  std::filesystem::create_directories(g.session.folder / "scans");
  const double times[] = {5.0, 6.0, 25.0, 45.0, 46.0};
  const Pose3 drift = mt::randomPose(2.0, 0.4, 3);
  for (int k = 0; k < 5; ++k) {
    const Pose3 truth = mt::garageSensorPose(times[k]);
    geometry::PointCloud cloud;
    cloud.points = mt::garageScan(truth, 0.01, 100 + k, 2);
    const std::string file = "scans/scan_" + std::to_string(k) + ".pcd";
    io::writePointCloud(g.session.folder / file, cloud);
    session::Scan scan;
    scan.id = 200 + k;
    scan.file = file;
    scan.t_begin = times[k] - 0.1;
    scan.t_end = times[k];
    scan.odometry = times[k] > 40 ? Pose3(truth * drift) : truth;
    g.session.scans.push_back(scan);
    g.truth.push_back(truth);
  }
  return g;
}

nlohmann::json stepOptions() {
  return {{"search_radius", 6.0}, {"voxel_size", 0.15}, {"correspondence_distances", {2.0, 1.0, 0.3}}};
}

TEST(LoopsStep, AcceptsTheVerifiedLoopWithScoreAndReason) {
  GarageSession g = writeGarageSession("loops_step_propose");
  // An existing loop elsewhere (5 s -> 25 s) is kept; it is accepted, so it takes part in the
  // consistency check with the new loop.
  session::LoopClosure old;
  old.id = 7;
  old.from = 200;
  old.to = 202;
  old.measurement = g.truth[0].inverse() * g.truth[2];
  old.status = session::LoopStatus::Accepted;
  old.origin = session::LoopOrigin::Manual;
  g.session.loop_closures.push_back(old);

  auto step = StepRegistry::standard().create("loops", stepOptions());
  Progress progress;
  StepResult result = step->run(g.session, progress);
  ASSERT_TRUE(result.command) << result.summary.text;
  session::Session after = g.session;
  result.command->apply(after);
  // One revisit (5/6 s -> 45/46 s): one loop.
  ASSERT_EQ(after.loop_closures.size(), 2u) << result.summary.text;
  EXPECT_EQ(after.loop_closures.front().id, 7);
  const auto& loop = after.loop_closures[1];
  EXPECT_GT(loop.id, 7);
  EXPECT_EQ(loop.status, session::LoopStatus::Accepted) << loop.reason;
  EXPECT_EQ(loop.origin, session::LoopOrigin::Auto);
  EXPECT_TRUE(loop.verified);
  EXPECT_NE(loop.reason.find("consistent with 1 other loops"), std::string::npos) << loop.reason;
  // The radius search and place recognition both find this revisit; either may win it.
  EXPECT_EQ(loop.method.rfind("plane-icp", 0), 0u) << loop.method;
  EXPECT_GE(loop.fitness, 0.7);
  EXPECT_GT(loop.score, 0.5);
  EXPECT_GT(loop.information.trace(), 0.0);
  const Pose3 truth = g.truth[static_cast<std::size_t>(loop.from - 200)].inverse() *
                      g.truth[static_cast<std::size_t>(loop.to - 200)];
  EXPECT_LT(mt::translationError(loop.measurement, truth), 0.02);
  EXPECT_LT(mt::rotationErrorDeg(loop.measurement, truth), 0.2);
  EXPECT_EQ(result.summary.figures["proposed"], 1);
  EXPECT_EQ(result.summary.figures["accepted"], 1);
  EXPECT_EQ(result.summary.figures["kept_proposed"], 0);
  EXPECT_NE(result.summary.text.find("1 accepted"), std::string::npos) << result.summary.text;

  // Run again on the result: the revisit is known now, nothing new is proposed.
  StepResult again = step->run(after, progress);
  EXPECT_FALSE(again.command);
  EXPECT_EQ(again.summary.figures["proposed"], 0);
  EXPECT_GE(again.summary.figures["already_known"].get<int>() + again.summary.figures["near_known"].get<int>(), 1);
  // Undo gives the session back.
  result.command->revert(after);
  EXPECT_EQ(after.loop_closures.size(), 1u);
}

TEST(LoopsStep, WithoutAutoAcceptTheVerifiedLoopStaysProposed) {
  GarageSession g = writeGarageSession("loops_step_no_auto");
  nlohmann::json o = stepOptions();
  o["auto_accept"] = false;
  auto step = makeLoopsStep(o);
  EXPECT_EQ(step->options()["auto_accept"], false);
  Progress progress;
  StepResult result = step->run(g.session, progress);
  ASSERT_TRUE(result.command) << result.summary.text;
  session::Session after = g.session;
  result.command->apply(after);
  ASSERT_EQ(after.loop_closures.size(), 1u);
  const auto& loop = after.loop_closures[0];
  EXPECT_EQ(loop.status, session::LoopStatus::Proposed);
  EXPECT_TRUE(loop.verified);
  // The only loop: checked against the odometry alone (drift 0.4 m, 2 deg).
  EXPECT_NE(loop.reason.find("agrees with the odometry"), std::string::npos) << loop.reason;
  EXPECT_EQ(result.summary.figures["accepted"], 0);
  EXPECT_EQ(result.summary.figures["kept_proposed_reasons"]["auto_accept off"], 1);
}

TEST(LoopsStep, ARejectedRevisitIsNotProposedAgainAndBadLoopsStayProposed) {
  GarageSession g = writeGarageSession("loops_step_rejected");
  session::LoopClosure old;
  old.id = 7;
  old.from = 200;
  old.to = 203;
  old.status = session::LoopStatus::Rejected;
  old.origin = session::LoopOrigin::Manual;
  g.session.loop_closures.push_back(old);
  Progress progress;
  StepResult result = makeLoopsStep(stepOptions())->run(g.session, progress);
  EXPECT_FALSE(result.command) << result.summary.text;
  EXPECT_EQ(result.summary.figures["already_known"], 1);
  EXPECT_GE(result.summary.figures["near_rejected"].get<int>(), 1);

  // An accepted loop that is wrong by 3 m over a few metres of path is implausible against the
  // odometry: it is left as it is (accepted loops are never changed) but does not outvote the new
  // one, which is then judged by the odometry alone and accepted.
  g.session.loop_closures[0].status = session::LoopStatus::Accepted;
  g.session.loop_closures[0].from = 200;
  g.session.loop_closures[0].to = 202;
  Pose3 bad = g.truth[0].inverse() * g.truth[2];
  bad.translation() += Eigen::Vector3d(3.0, 0.0, 0.0);
  g.session.loop_closures[0].measurement = bad;
  result = makeLoopsStep(stepOptions())->run(g.session, progress);
  ASSERT_TRUE(result.command) << result.summary.text;
  session::Session after = g.session;
  result.command->apply(after);
  ASSERT_EQ(after.loop_closures.size(), 2u);
  EXPECT_EQ(after.loop_closures[1].status, session::LoopStatus::Accepted);
  EXPECT_TRUE(after.loop_closures[1].verified);
  EXPECT_NE(after.loop_closures[1].reason.find("the only plausible loop: agrees with the odometry"), std::string::npos)
      << after.loop_closures[1].reason;
  EXPECT_EQ(after.loop_closures[0].measurement.matrix(), bad.matrix());  // accepted loops are not touched
}

TEST(LoopsStep, TheGarageFigureEightClosesWithinTwentyCentimetres) {
  // The demo garage drive, one scan a second for 60 s, odometry drifting in the world frame by
  // 0.03 deg/s of yaw and 1 cm/s: after ~45 s the drive crosses its own path.
  GarageSession g;
  g.session.folder = mt::freshTempDir("loops_step_figure_eight");
  std::filesystem::create_directories(g.session.folder / "scans");
  for (int k = 0; k <= 60; ++k) {
    const double t = k;
    const Pose3 truth = mt::garageSensorPose(t);
    geometry::PointCloud cloud;
    cloud.points = mt::garageScan(truth, 0.01, 500 + k, 3);
    const std::string file = "scans/scan_" + std::to_string(k) + ".pcd";
    io::writePointCloud(g.session.folder / file, cloud);
    Pose3 drift = Pose3::Identity();
    drift.linear() = Eigen::AngleAxisd(0.03 * t * M_PI / 180.0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    drift.translation() = Eigen::Vector3d(0.01 * t, 0.0, 0.0);
    session::Scan scan;
    scan.id = k;
    scan.file = file;
    scan.t_begin = t - 0.1;
    scan.t_end = t;
    scan.odometry = Pose3(drift * truth);
    g.session.scans.push_back(scan);
    g.truth.push_back(truth);
  }
  Progress progress;
  StepResult result = makeLoopsStep(nlohmann::json::object())->run(g.session, progress);
  ASSERT_TRUE(result.command) << result.summary.text;
  session::Session after = g.session;
  result.command->apply(after);
  std::printf("[figure eight] %s\n", result.summary.text.c_str());
  std::size_t accepted = 0;
  for (const auto& loop : after.loop_closures) {
    const Pose3 truth = g.truth[static_cast<std::size_t>(loop.from)].inverse() * g.truth[static_cast<std::size_t>(loop.to)];
    const double dt = mt::translationError(loop.measurement, truth), dr = mt::rotationErrorDeg(loop.measurement, truth);
    std::printf("[figure eight] loop %lld -> %lld %s: %.3f m, %.3f deg off the truth; %s\n", static_cast<long long>(loop.from),
                static_cast<long long>(loop.to), session::loopStatusName(loop.status), dt, dr, loop.reason.c_str());
    if (loop.status != session::LoopStatus::Accepted) continue;
    ++accepted;
    EXPECT_LT(dt, 0.2);
    EXPECT_LT(dr, 1.0);
  }
  EXPECT_GE(accepted, 1u) << result.summary.text;
  EXPECT_LE(after.loop_closures.size(), 100u);
}

TEST(LoopsStep, GuessedPairsFromPlaceRecognitionGoThroughTheStep) {
  GarageSession g = writeGarageSession("loops_step_guessed");
  // The late scans' odometry is 20 m off: beyond the search radius, only a guess finds them.
  for (int k = 3; k < 5; ++k) g.session.scans[static_cast<std::size_t>(k)].odometry->translation() += Eigen::Vector3d(20, 0, 0);
  std::size_t calls = 0;
  const GuessedPairSource guess = [&](const std::vector<registration::LoopScan>& scans, const registration::LoopCloudLoader& load) {
    ++calls;
    EXPECT_EQ(scans.size(), 5u);
    EXPECT_FALSE(load(0).empty());
    return std::vector<registration::GuessedPair>{{0, 4, Pose3(g.truth[0].inverse() * g.truth[4]), "scan-context"}};
  };
  LoopsStepOptions options = loopsOptionsFromJson(stepOptions());
  options.place_recognition = false;  // only the guess given here
  Progress progress;
  StepResult result = makeLoopsStepWithGuesses(options, guess)->run(g.session, progress);
  EXPECT_EQ(calls, 1u);
  ASSERT_TRUE(result.command) << result.summary.text;
  EXPECT_EQ(result.summary.figures["guessed_pairs"], 1);
  session::Session after = g.session;
  result.command->apply(after);
  ASSERT_EQ(after.loop_closures.size(), 1u);
  const auto& loop = after.loop_closures[0];
  EXPECT_EQ(loop.method, "plane-icp (scan-context)");
  const Pose3 truth = g.truth[0].inverse() * g.truth[4];
  EXPECT_LT(mt::translationError(loop.measurement, truth), 0.02);
  // Alone, it is checked against the odometry, which is 20 m off: it stays proposed for the
  // operator (two consistent place-recognition loops would verify each other).
  EXPECT_EQ(loop.status, session::LoopStatus::Proposed);
  EXPECT_NE(loop.reason.find("disagrees with the odometry"), std::string::npos) << loop.reason;
  EXPECT_EQ(result.summary.figures["kept_proposed_reasons"]["odometry-disagrees"], 1);
  EXPECT_NO_THROW(makeLoopsStepWithGuesses(LoopsStepOptions{}, {}));
  options.accept_min_fitness = 2.0;
  EXPECT_THROW(makeLoopsStepWithGuesses(options, {}), std::invalid_argument);
}

TEST(LoopsStep, PlaceRecognitionClosesARevisitBeyondTheSearchRadius) {
  GarageSession g = writeGarageSession("loops_step_place_recognition");
  // The late scans' odometry is 20 m and 30 deg off: the radius search cannot pair them.
  Pose3 offset = Pose3::Identity();
  offset.linear() = Eigen::AngleAxisd(M_PI / 6, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  offset.translation() = Eigen::Vector3d(20, -5, 0);
  for (int k = 3; k < 5; ++k) {
    auto& odometry = *g.session.scans[static_cast<std::size_t>(k)].odometry;
    odometry = offset * odometry;
  }
  nlohmann::json options = stepOptions();
  options["place_recognition_options"] = {{"min_time_separation", 10.0}};
  Progress progress;

  // Off: nothing within the radius, nothing found.
  options["place_recognition"] = false;
  StepResult off = makeLoopsStep(options)->run(g.session, progress);
  EXPECT_FALSE(off.command) << off.summary.text;
  EXPECT_EQ(off.summary.figures["place_recognition_matches"], 0);
  EXPECT_EQ(off.summary.text.find("place recognition"), std::string::npos) << off.summary.text;

  // On (the default): Scan Context finds the revisit, the step registers it to the truth.
  options.erase("place_recognition");
  StepResult on = makeLoopsStep(options)->run(g.session, progress);
  std::printf("[place recognition] %s\n", on.summary.text.c_str());
  ASSERT_TRUE(on.command) << on.summary.text;
  EXPECT_GE(on.summary.figures["place_recognition_matches"].get<int>(), 1);
  EXPECT_GE(on.summary.figures["place_recognition_loops"].get<int>(), 1);
  EXPECT_NE(on.summary.text.find("place recognition: "), std::string::npos) << on.summary.text;
  session::Session after = g.session;
  on.command->apply(after);
  ASSERT_FALSE(after.loop_closures.empty());
  // The revisit is among them, registered to the truth. The garage is nearly symmetric, so a
  // look-alike match may come too: it agrees with no other loop, and nothing is accepted (a lone
  // loop 20 m away from the odometry stays for the operator; see place_recognition.hpp).
  std::size_t revisits = 0;
  for (const auto& loop : after.loop_closures) {
    EXPECT_EQ(loop.method, "plane-icp (scan-context)");
    const auto index = [&](std::int64_t id) { return static_cast<std::size_t>(id - 200); };
    const Pose3 truth = g.truth[index(loop.from)].inverse() * g.truth[index(loop.to)];
    const bool right = mt::translationError(loop.measurement, truth) < 0.05 && mt::rotationErrorDeg(loop.measurement, truth) < 0.5;
    revisits += right && index(loop.from) < 2 && index(loop.to) >= 3 ? 1 : 0;
    EXPECT_TRUE(right || loop.status != session::LoopStatus::Accepted) << loop.from << " -> " << loop.to;
    EXPECT_FALSE(loop.reason.empty());
  }
  EXPECT_EQ(revisits, 1u) << on.summary.text;
}

TEST(LoopsStep, BadOptionsNameTheKey) {
  const auto expectBad = [](const nlohmann::json& options, const std::string& what) {
    try {
      makeLoopsStep(options);
      ADD_FAILURE() << options.dump() << ": no error";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  expectBad({{"serch_radius", 5.0}}, "serch_radius");
  expectBad({{"search_radius", "far"}}, "search_radius");
  expectBad({{"method", "gicp"}}, "method");
  expectBad({{"min_fitness", 1.5}}, "min_fitness");
  expectBad({{"correspondence_distances", nlohmann::json::array()}}, "correspondence_distances");
  expectBad({{"auto_accept", 1}}, "auto_accept");
  expectBad({{"max_loops", -1}}, "max_loops");
  expectBad({{"drift_fraction", -0.1}}, "drift_fraction");
  expectBad({{"tries_per_revisit", 0}}, "tries_per_revisit");
  expectBad({{"place_recognition", "yes"}}, "place_recognition");
  expectBad({{"place_recognition_options", 3}}, "place_recognition_options");
  expectBad({{"place_recognition_options", {{"max_distnce", 0.2}}}}, "place_recognition_options.max_distnce");
  expectBad({{"place_recognition_options", {{"max_distance", 2.0}}}}, "max_distance");
  expectBad({{"place_recognition_options", {{"accumulate_scans", -1}}}}, "place_recognition_options.accumulate_scans");
  expectBad({{"place_recognition_options", {{"scan_spacing", -1.0}}}}, "place_recognition_options.scan_spacing");
  // Off, its options are not checked (nothing uses them).
  EXPECT_NO_THROW(makeLoopsStep({{"place_recognition", false}, {"place_recognition_options", {{"max_distance", 2.0}}}}));
  EXPECT_EQ(makeLoopsStep(nlohmann::json::object())->options()["method"], "plane-icp");
  // Every option round-trips through its JSON.
  const nlohmann::json defaults = makeLoopsStep(nlohmann::json::object())->options();
  EXPECT_EQ(defaults["auto_accept"], true);
  EXPECT_EQ(defaults["max_loops"], 100);
  EXPECT_EQ(makeLoopsStep(defaults)->options(), defaults);
  EXPECT_EQ(defaults["place_recognition"], true);
  EXPECT_EQ(defaults["place_recognition_options"]["accumulate_scans"], 10);
  nlohmann::json changed = defaults;
  changed["place_recognition"] = false;
  changed["place_recognition_options"] = {{"max_distance", 0.2},   {"min_time_separation", 12.0},
                                          {"accumulate_scans", 4}, {"verify_overlap", false},
                                          {"min_fitness", 0.65},   {"max_registrations_per_scan", 3},
                                          {"scan_spacing", 2.0}};
  const nlohmann::json back = makeLoopsStep(changed)->options();
  EXPECT_EQ(back["place_recognition"], false);
  for (const auto& [key, value] : changed["place_recognition_options"].items()) {
    EXPECT_EQ(back["place_recognition_options"][key], value) << key;
  }
  EXPECT_EQ(back["place_recognition_options"].size(), defaults["place_recognition_options"].size());
  EXPECT_EQ(makeLoopsStep(back)->options(), back);
}

TEST(LoopsStep, NeedsPosedScans) {
  session::Session s;
  s.scans.push_back(session::Scan{});
  Progress progress;
  EXPECT_THROW(makeLoopsStep({})->run(s, progress), std::runtime_error);
}

TEST(RegisterCommand, PrintsTheTransformAndWritesItAndTheJson) {
  GarageSession g = writeGarageSession("register_command");
  const auto dir = g.session.folder;
  const Pose3 truth = g.truth[0].inverse() * g.truth[1];
  const auto run = mt::runMapstation({"register", (dir / "scans/scan_1.pcd").string(), (dir / "scans/scan_0.pcd").string(),
                                      "--voxel", "0.15", "--threads", "2", "-o", (dir / "T.txt").string(), "--json",
                                      (dir / "r.json").string()});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("T_target_source"), std::string::npos);
  EXPECT_NE(run.out.find("fitness"), std::string::npos);
  EXPECT_NE(run.out.find("iterations"), std::string::npos);
  const Pose3 written = registration::readTransformFile(dir / "T.txt");
  EXPECT_LT(mt::translationError(written, truth), 0.02);
  const auto json = nlohmann::json::parse(mt::readFileText(dir / "r.json"));
  EXPECT_EQ(json["status"], "converged");
  EXPECT_EQ(json["method"], "plane-icp");

  // From the written result as --init, with NDT.
  const auto ndt = mt::runMapstation({"register", (dir / "scans/scan_1.pcd").string(), (dir / "scans/scan_0.pcd").string(),
                                      "--method", "ndt", "--init", (dir / "T.txt").string()});
  EXPECT_EQ(ndt.exit_code, 0) << ndt.err;

  // An explicit coarse-to-fine schedule (NDT cells here), from identity.
  const auto scheduled = mt::runMapstation({"register", (dir / "scans/scan_1.pcd").string(),
                                            (dir / "scans/scan_0.pcd").string(), "--method", "ndt", "--schedule",
                                            "4,2,1,0.5", "-o", (dir / "T_ndt.txt").string()});
  ASSERT_EQ(scheduled.exit_code, 0) << scheduled.err;
  EXPECT_LT(mt::translationError(registration::readTransformFile(dir / "T_ndt.txt"), truth), 0.02);
}

TEST(RegisterCommand, BadInputExitsWithAClearMessage) {
  const auto dir = mt::freshTempDir("register_command_bad");
  auto run = mt::runMapstation({"register", "only_one.pcd"});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("SOURCE and TARGET"), std::string::npos) << run.err;
  run = mt::runMapstation({"register", "a.pcd", "b.pcd", "--method", "gicp"});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("gicp"), std::string::npos);
  run = mt::runMapstation({"register", "a.pcd", "b.pcd", "--schedule", "0.5,1"});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("coarse to fine"), std::string::npos) << run.err;
  run = mt::runMapstation({"register", "a.pcd", "b.pcd", "--schedule", "1,,0.5"});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("positive numbers"), std::string::npos) << run.err;
  run = mt::runMapstation({"register", (dir / "missing.pcd").string(), (dir / "missing2.pcd").string()});
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.err.find("missing.pcd"), std::string::npos) << run.err;
  // A single plane: the registration fails cleanly with the reason.
  geometry::PointCloud plane;
  for (int i = 0; i < 50; ++i) {
    for (int j = 0; j < 50; ++j) plane.points.emplace_back(0.2 * i, 0.2 * j, 0.0);
  }
  io::writePointCloud(dir / "plane.pcd", plane);
  run = mt::runMapstation({"register", (dir / "plane.pcd").string(), (dir / "plane.pcd").string()});
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.err.find("degenerate"), std::string::npos) << run.err;
}

}  // namespace
}  // namespace mapstation::pipeline
