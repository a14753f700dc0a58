// Issue #18's crash, replayed action by action through the GUI test driver: the operator's last
// actions before the segfault in glibc's unlink_chunk (two loops added and aligned, accept /
// reject / undo / redo / delete, point budget 7 M and point size typed as 150000, posegraph,
// refine three times (one under a grid stroke, once refused, now kept with the stroke; one cancelled), paint, plan, the plan animation
// at 50x, Pause, and the ~7 s after Pause in which it died, with the autosave that 28 minutes of
// unsaved edits make due). Under ASan+UBSan (the sanitizer stage) any heap error on the way stops
// the run. Each step asserts its visible effect, so the replay cannot pass by doing nothing.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include "gui_soak_actions.hpp"
#include "mapstation/gui/step_panels.hpp"
#include "mapstation/session/autosave.hpp"

namespace mapstation::test::soak {
namespace {

using Clock = std::chrono::steady_clock;

TEST(GuiSoakReplay, TheIssueSequenceBeforeTheCrash) {
  const auto dir = makeSoakSession("gui_soak_replay");
  GuiTestDriver d(guiTestPipeline(soakRegistry()), ClickScroll::AsDrawn);
  // A clock the test moves on: the autosave of "28 minutes" of edits comes due when it says.
  auto now = Clock::now();
  d.app->setClock([&now] { return now; });
  Soak soak(d, dir, 18);
  soak.open();
  gui::PanelState& st = d.app->state();
  const auto& session = d.app->session();
  soak.orbitOrZoom();

  // Two loops added by picks in the graph view (a click on the trajectory picks the nearest scan),
  // each aligned (the real align step: ICP of the two scans).
  d.tap(GLFW_KEY_2);
  const std::size_t loops_before = session.loop_closures.size();
  for (const auto& [a, b] : {std::pair{1, 2}, std::pair{4, 5}}) {
    ASSERT_TRUE(soak.addLoopBetween(a, b)) << "scans " << a << " and " << b;
    ASSERT_TRUE(soak.selectLoop(static_cast<int>(session.loop_closures.size()) - 1));
    soak.loopButton("align");
    soak.waitForJob();
    soak.scanLog();
  }
  EXPECT_EQ(session.loop_closures.size(), loops_before + 2);
  EXPECT_GE(soak.counts.jobs_applied, 2) << "both Aligns applied";

  // Accept, reject, undo, redo, delete.
  ASSERT_TRUE(soak.selectLoop(static_cast<int>(session.loop_closures.size()) - 1));
  soak.loopButton("accept");
  EXPECT_EQ(session.loop_closures.back().status, session::LoopStatus::Accepted);
  ASSERT_TRUE(soak.selectLoop(0));
  soak.loopButton("reject");
  EXPECT_EQ(session.loop_closures.front().status, session::LoopStatus::Rejected);
  soak.undoOrRedo(true);
  EXPECT_NE(session.loop_closures.front().status, session::LoopStatus::Rejected);
  soak.undoOrRedo(false);
  EXPECT_EQ(session.loop_closures.front().status, session::LoopStatus::Rejected);
  ASSERT_TRUE(soak.selectLoop(1));
  soak.loopButton("delete");
  EXPECT_EQ(session.loop_closures.size(), loops_before + 1);

  // Point budget 7 M and point size 150000, typed into the sliders (Ctrl+click).
  ASSERT_TRUE(soak.press("header/view"));
  soak.typeInto("view/point_budget", "7000000");
  EXPECT_EQ(st.point_budget, 7000000);
  soak.typeInto("view/point_size", "150000");
  EXPECT_EQ(st.point_size, 6.0f) << "clamped to the slider's range";
  soak.checkConsistent();

  // Posegraph, then refine three times: applied, refused (a stroke while it runs), cancelled. The
  // runs to apply start at once; the one to refuse 2 s late, the one to cancel when cancelled.
  setStepDelay(0);
  ASSERT_TRUE(soak.runStep("posegraph"));
  soak.waitForJob();
  soak.scanLog();
  EXPECT_FALSE(session.scans.back().optimized == std::nullopt) << st.last_summary["posegraph"];
  ASSERT_TRUE(soak.runStep("refine"));
  soak.waitForJob();
  soak.scanLog();
  const int applied = soak.counts.jobs_applied;
  setStepDelay(2000);
  const std::uint64_t grid_before = session.revisions.grid;
  soak.strokeDuringJob("refine");  // the issue's refused refine: a grid stroke spoils it no more
  EXPECT_EQ(soak.counts.jobs_refused, 0) << "the refine under a grid stroke is kept";
  EXPECT_EQ(soak.counts.jobs_applied, applied + 1) << "the refine under a grid stroke is applied";
  EXPECT_NE(session.revisions.grid, grid_before) << "and the stroke is kept beside it";
  const int applied_with_stroke = soak.counts.jobs_applied;
  setStepDelay(30000);  // the panel scrolls to the job bar's Cancel before this refine begins
  ASSERT_TRUE(soak.runStep("refine"));
  soak.cancelJob();
  setStepDelay(2000);
  soak.waitForJob();
  soak.scanLog();
  EXPECT_EQ(soak.counts.jobs_cancelled, 1);
  EXPECT_EQ(soak.counts.jobs_applied, applied_with_stroke);

  // Paint, plan.
  soak.paintStroke(gui::GridTool::Obstacle);
  soak.paintStroke(gui::GridTool::NoGoBrush);
  d.app->state().editor.tool = gui::GridTool::Navigate;
  ASSERT_TRUE(soak.runStep("plan"));
  soak.waitForJob();
  soak.scanLog();
  ASSERT_FALSE(session.plan.empty()) << st.last_summary["plan"];
  d.frames(2);
  ASSERT_TRUE(st.plan_motion);

  // The animation at 50x, then Pause.
  soak.timePasses(1);
  ASSERT_TRUE(soak.press("plan/play"));
  ASSERT_TRUE(st.plan_playing);
  soak.typeInto("plan/speed", "50");
  EXPECT_FLOAT_EQ(st.plan_speed, 50.0f);
  const double t0 = st.plan_time;
  soak.timePasses(10);
  EXPECT_GT(st.plan_time, t0) << "the robot moves";
  if (!st.plan_playing) soak.press("plan/play");  // it ran to the end: play again from the start
  soak.press("plan/play");
  EXPECT_FALSE(st.plan_playing);
  const double paused_at = st.plan_time;

  // The ~7 s after Pause: frames as the window draws them, with the autosave of the unsaved
  // edits coming due (the clock moved on by the session's 28 minutes).
  now += std::chrono::minutes(28);
  const auto start = Clock::now();
  while (Clock::now() - start < std::chrono::seconds(7)) {
    d.frame();
    std::this_thread::sleep_for(std::chrono::milliseconds(30));
  }
  d.app->autosaver().wait();
  d.frames(2);
  EXPECT_DOUBLE_EQ(st.plan_time, paused_at);
  EXPECT_TRUE(std::filesystem::exists(dir / session::kAutosaveFileName)) << "the autosave came due";
  soak.scanLog();
  soak.checkConsistent();
  soak.undoAllAndCompare();
  std::printf("[gui soak replay] %s\n", soak.counts.summary().c_str());
  if (::testing::Test::HasFailure()) {
    for (const auto& line : st.log) std::printf("log: %s\n", line.text.c_str());
  }
}

}  // namespace
}  // namespace mapstation::test::soak
