// A long randomized interaction through the GUI test driver (issue #18's crash hunt): every panel
// action of gui_soak_actions.hpp at random — widget clicks, keys, undo / redo, picks, orbit and
// zoom, the real steps run from their panels (jobs started, cancelled, and refused because a grid
// stroke changed the session under them), Add loop and Align, accept / reject / delete, typed
// values far out of range, grid strokes and no-go polygons, the plan animation (play, pause, seek,
// 50x), view switches, the session reopened and recovered from its autosave. A fixed seed replays
// the same actions. After every action the session must hold together and typed values stay in
// range; at the end, undoing everything since the last open gives back the session as opened.
//
// MAPSTATION_SOAK_ACTIONS sets the length (default 60, the CI size: about 25 s in Release on the 2 shared cores, a
// minute under ASan+UBSan) and MAPSTATION_SOAK_SEED the seed (default 1; it fixes the actions,
// while when a job ends depends on the machine). The long runs go through the sanitizer build:
// scripts/bench_tools/gui_soak.sh runs many seeds and writes bench-results/gui_soak.md.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "gui_soak_actions.hpp"

namespace mapstation::test::soak {
namespace {

int envInt(const char* name, int fallback) {
  const char* v = std::getenv(name);
  return v && *v ? std::atoi(v) : fallback;
}

// Runs `actions` random actions with `seed`; false (and a failure naming the action) when the
// session stopped holding together.
void runSoak(const std::string& name, int seed, int actions, bool expect_jobs = true,
             ActionWeights weights = ActionWeights::Current) {
  const auto dir = makeSoakSession(name);
  GuiTestDriver d(guiTestPipeline(soakRegistry()), ClickScroll::AsDrawn);
  Soak soak(d, dir, static_cast<std::uint32_t>(seed), weights);
  soak.open();
  const bool times = std::getenv("MAPSTATION_SOAK_TIMES") != nullptr;  // each action's wall time
  for (int a = 0; a < actions; ++a) {
    const auto t0 = std::chrono::steady_clock::now();
    soak.randomAction();
    if (times) std::printf("[gui soak] %d %s: %.2f s\n", a, soak.last_action.c_str(), std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    soak.checkConsistent();
    if (::testing::Test::HasFailure()) {
      // What led there: the last actions and the GUI's last log lines (a failure must be
      // diagnosable from the log of a half-hour run alone).
      std::string recent, log;
      for (const auto& action : soak.recent_actions) recent += "\n  " + action;
      const auto& lines = d.app->state().log;
      for (std::size_t i = lines.size() > 15 ? lines.size() - 15 : 0; i < lines.size(); ++i) log += "\n  " + lines[i].text;
      ADD_FAILURE() << "seed " << seed << " failed at action " << a << " (" << soak.last_action << ")\nthe actions before it:" << recent
                    << "\nthe GUI's log:" << log;
      return;
    }
    soak.rememberAction();
  }
  soak.undoAllAndCompare();
  EXPECT_GT(soak.counts.undone + soak.counts.reopened, 0) << "the run changed nothing: the actions do not reach the session";
  if (expect_jobs) {
    EXPECT_GT(soak.counts.jobs_started, 0);
  }
  std::printf("[gui soak] seed %d: %s\n", seed, soak.counts.summary().c_str());
}

TEST(GuiSoak, RandomizedInteractionHoldsTogether) {
  runSoak("gui_soak", envInt("MAPSTATION_SOAK_SEED", 1), envInt("MAPSTATION_SOAK_ACTIONS", 60));
}

// The crop and export actions reach their effects (the random soak counts them, this asserts them):
// boxes aimed at drawn points select and delete (the scene then draws fewer points), deletions are
// undone, and every part goes through the Export panel and the file dialog into a file.
TEST(GuiSoak, CropAndExportActionsReachTheirEffects) {
  const auto dir = makeSoakSession("gui_soak_tools");
  GuiTestDriver d(guiTestPipeline(soakRegistry()), ClickScroll::AsDrawn);
  Soak soak(d, dir, 5);
  soak.open();
  setStepDelay(0);
  ASSERT_TRUE(soak.runStep("plan"));  // the plan to export
  soak.waitForJob();
  soak.timePasses(2);
  ASSERT_FALSE(d.app->session().plan.empty());
  auto& c = soak.counts;
  for (int i = 0; i < 60 && (c.crops_deleted < 2 || c.crops_undone < 1) && !::testing::Test::HasFailure(); ++i) {
    soak.last_action = "crop " + std::to_string(i);
    soak.crop();
  }
  d.app->state().export_ui.pose_set = 1;  // odometry (the session has no refined poses, the default set)
  for (int i = 0; i < 60 && (!c.exports_map || !c.exports_poses || !c.exports_grid || !c.exports_plan) && !::testing::Test::HasFailure(); ++i) {
    soak.last_action = "export " + std::to_string(i);
    soak.exportPart();
  }
  setStepDelay(2000);
  std::printf("[gui soak tools] %s\n", c.summary().c_str());
  EXPECT_GE(c.crops_deleted, 2);
  EXPECT_GE(c.crops_undone, 1);
  EXPECT_GE(c.exports_map, 1);
  EXPECT_GE(c.exports_poses, 1);
  EXPECT_GE(c.exports_grid, 1);
  EXPECT_GE(c.exports_plan, 1);
  soak.undoAllAndCompare();
}

// Seeds that found something, kept at the length and with the action weights that found them.
// Seed 2, action 12: a click on the point budget slider set 41703 (range 50000..20000000):
// ImGui 1.86's logarithmic SliderInt; the panel now uses a float slider (panels.cpp).
TEST(GuiSoak, Seed2PointBudgetClickStaysInRange) {
  runSoak("gui_soak_seed2", 2, 13, /*expect_jobs=*/false, ActionWeights::BeforeCropAim);
}

}  // namespace
}  // namespace mapstation::test::soak
