// A session whose odometry came from another system, driven in the headless GUI: a simulated
// garage drive with drifted odometry (`simulate --drifted-odometry`) imported as `mapstation new
// --scans ... --odometry FILE --timestamps FILE` does, then only the panels' buttons: Run loops
// (no odometry step is run: the imported poses and edges stand in for it), the verified loops
// shown as "accepted (auto)" with their score, Run posegraph, reject one loop and undo that.
// MAPSTATION_SCREENSHOTS=folder writes the loops view as gui-imported-odometry-loops.png there.
#include <gtest/gtest.h>
#include <imgui.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>  // key numbers (the headless platform maps keys like the GLFW backend)

#include "gui_test_driver.hpp"
#include "mapstation/gui/panels.hpp"
#include "mapstation/io/trajectory_io.hpp"
#include "mapstation/session/new_session.hpp"
#include "mapstation/simulation/session_simulator.hpp"
#include "test_data.hpp"

namespace mapstation::gui {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using session::LoopStatus;

double secondsSince(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// Simulates the drive and imports it with the drifted odometry; returns the session folder.
fs::path importedOdometrySession(const fs::path& dir) {
  simulation::SimulationOptions sim;
  sim.output_dir = dir / "sim";
  sim.duration = 60.0;  // the garage's first lobe closes after about 45 s
  sim.sensor = simulation::LidarModel::Mid360;
  sim.seed = 1;
  sim.write_imu = false;
  sim.write_drifted_odometry = true;
  const simulation::SimulationResult simulated = simulation::simulateSession(sim);
  std::printf("[imported odometry] %s\n", simulated.summary().c_str());
  const fs::path truth = sim.output_dir / "ground_truth" / "scan_poses.tum";
  const fs::path times = sim.output_dir / "times.txt";
  {
    std::ofstream out(times);
    for (const auto& p : io::readTrajectory(truth, io::TrajectoryFormat::Tum)) out << std::to_string(p.t) << "\n";
  }
  session::NewSessionOptions options;
  options.session_dir = dir / "session";
  options.scans = (sim.output_dir / "scans" / "*.pcd").string();
  options.odometry = sim.output_dir / simulated.drifted_odometry;
  options.timestamps = times;
  EXPECT_EQ(options.validate(), "");
  const session::NewSessionResult created = session::createNewSession(options);
  std::printf("%s", created.summary().c_str());
  return options.session_dir;
}

std::string logTail(GuiApp& app, std::size_t n = 8) {
  std::string out;
  const auto& log = app.state().log;
  for (std::size_t i = log.size() > n ? log.size() - n : 0; i < log.size(); ++i) out += "  " + log[i].text + "\n";
  return out;
}

std::string errorsLogged(GuiApp& app) {
  std::string errors;
  for (const auto& line : app.state().log) {
    if (line.level == LogLevel::Error) errors += line.text + "\n";
  }
  return errors;
}

TEST(ImportedOdometry, LoopsAndPoseGraphFromThePanelsWithAutoAcceptedLoops) {
  const auto t_all = Clock::now();
  // The drive is ~280 MB of scans: removed when the test ends, whichever way.
  struct RemovedAtEnd {
    fs::path dir;
    ~RemovedAtEnd() {
      std::error_code ignored;
      fs::remove_all(dir, ignored);
    }
  } temp{test::freshTempDir("gui_imported_odometry")};
  const fs::path dir = importedOdometrySession(temp.dir);
  const double t_made = secondsSince(t_all);

  test::GuiTestDriver d(test::guiTestPipeline(), test::ClickScroll::IntoPanel);
  ASSERT_TRUE(d.app->openSession(dir)) << logTail(*d.app);
  d.waitForClouds(60);
  const auto& s = d.app->session();
  ASSERT_GT(s.scans.size(), 100u);
  for (const auto& scan : s.scans) {
    ASSERT_TRUE(scan.odometry) << "scan " << scan.id << " has no imported odometry pose";
    ASSERT_FALSE(scan.optimized);
  }
  ASSERT_GE(s.edges.size(), s.scans.size() - 1) << "no odometry edges were imported";
  ASSERT_TRUE(s.loop_closures.empty());

  // Run loops from its section, without running odometry first.
  auto t0 = Clock::now();
  ASSERT_TRUE(d.openSection("loops"));
  ASSERT_TRUE(d.click("loops/run"));
  // The budget is for a slow machine, not a speed check: loops on 600 scans take ~10 s in Release
  // and took over 120 s under the sanitizer build on a loaded machine.
  d.waitForJob(600);
  const double t_loops = secondsSince(t0);
  EXPECT_EQ(errorsLogged(*d.app), "") << logTail(*d.app);
  ASSERT_FALSE(d.app->jobs().running()) << "loops still running:\n" << logTail(*d.app);

  // The loop table: every loop has a row; the verified ones read "accepted (auto)" with a score.
  d.app->state().loop_filter = 0;
  d.frames(2);
  std::vector<session::LoopId> auto_accepted;
  for (const auto& loop : s.loop_closures) {
    const std::string id = std::to_string(loop.id);
    if (d.app->state().loop_filter == 0) {
      d.scrollTo("loops/row/" + id);
      EXPECT_TRUE(d.has("loops/status/" + id)) << "loop " << id << " has no status cell in the table";
    }
    std::printf("[imported odometry] loop %s: %lld -> %lld, %s, score %.2f%s, fitness %.2f, rmse %.3f: %s\n", id.c_str(),
                static_cast<long long>(loop.from), static_cast<long long>(loop.to), loopStatusLabel(loop).c_str(),
                loop.score, loop.verified ? " verified" : "", loop.fitness, loop.inlier_rmse, loop.reason.c_str());
    if (loopStatusLabel(loop) != "accepted (auto)") continue;
    auto_accepted.push_back(loop.id);
    EXPECT_TRUE(loop.verified) << "loop " << id;
    EXPECT_GT(loop.score, 0.0) << "loop " << id;
    EXPECT_FALSE(loop.reason.empty()) << "loop " << id;
  }
  ASSERT_GE(auto_accepted.size(), 1u) << "no loop was accepted automatically:\n" << logTail(*d.app);

  // The loops view, as the operator sees it after the run (the first accepted loop selected).
  ASSERT_TRUE(d.click("loops/row/" + std::to_string(auto_accepted.front())));
  d.app->state().view = View::Loops;
  d.app->state().request_top_view = true;
  d.app->state().request_frame = true;
  d.frames(4);
  d.scrollTo("loops/delete");  // the table, the selected loop's line and its buttons in the panel
  d.frames(1);
  if (const char* shots = std::getenv("MAPSTATION_SCREENSHOTS")) {
    const std::string file = std::string(shots) + "/gui-imported-odometry-loops.png";
    d.captureWindow(file);
    EXPECT_TRUE(fs::exists(file)) << logTail(*d.app);
  }

  // Run posegraph: optimized poses for every scan, moved off the drifted odometry.
  t0 = Clock::now();
  ASSERT_TRUE(d.openSection("posegraph"));
  ASSERT_TRUE(d.click("posegraph/run"));
  d.waitForJob(300);
  const double t_posegraph = secondsSince(t0);
  EXPECT_EQ(errorsLogged(*d.app), "") << logTail(*d.app);
  double largest_move = 0.0;
  for (const auto& scan : s.scans) {
    ASSERT_TRUE(scan.optimized) << "posegraph: scan " << scan.id << " has no optimized pose";
    largest_move = std::max(largest_move, (scan.optimized->translation() - scan.odometry->translation()).norm());
  }
  std::printf("[imported odometry] the pose graph moved a scan by up to %.3f m\n", largest_move);
  EXPECT_GT(largest_move, 0.05) << "the optimized poses are the odometry";

  // Reject the first auto-accepted loop with its button, then undo with Ctrl+Z.
  const session::LoopId id = auto_accepted.front();
  const std::size_t undo_before = d.app->stack().size();
  ASSERT_TRUE(d.click("loops/row/" + std::to_string(id)));
  ASSERT_TRUE(d.app->state().selected_loop && *d.app->state().selected_loop == id);
  ASSERT_TRUE(d.click("loops/reject"));
  ASSERT_EQ(s.findLoop(id)->status, LoopStatus::Rejected);
  EXPECT_EQ(loopStatusLabel(*s.findLoop(id)), "rejected");
  EXPECT_EQ(d.app->stack().size(), undo_before + 1) << "a reject is one undoable edit";
  d.key(GLFW_KEY_Z, /*ctrl=*/true);
  d.frames(2);
  ASSERT_EQ(s.findLoop(id)->status, LoopStatus::Accepted) << logTail(*d.app);
  EXPECT_EQ(s.findLoop(id)->origin, session::LoopOrigin::Auto);
  EXPECT_EQ(loopStatusLabel(*s.findLoop(id)), "accepted (auto)");
  EXPECT_TRUE(s.findLoop(id)->verified);
  EXPECT_EQ(errorsLogged(*d.app), "");

  std::printf("[imported odometry] simulate + import %.1f s, loops %.1f s (%zu loops, %zu accepted (auto)), "
              "posegraph %.1f s, total %.1f s\n",
              t_made, t_loops, s.loop_closures.size(), auto_accepted.size(), t_posegraph, secondsSince(t_all));
}

}  // namespace
}  // namespace mapstation::gui
