// The Soak's own bookkeeping (see gui_soak_actions.hpp): the random choice of the next action, the
// log lines counted, what must hold after every action, and the undo of everything at the end.
// The actions themselves are in the files named after their panels (gui_soak_*.cpp).
#include <gtest/gtest.h>
#include <imgui.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <set>
#include <thread>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include "gui_soak_actions.hpp"
#include "mapstation/gui/map_editor.hpp"
#include "mapstation/gui/step_panels.hpp"

namespace mapstation::test::soak {

using gui::GridTool;

Soak::Soak(GuiTestDriver& driver, std::filesystem::path folder, std::uint32_t seed, ActionWeights weights)
    : d_(driver), folder_(std::move(folder)), rng_(seed), weights_(weights) {}

int Soak::pick(int n) { return std::uniform_int_distribution<int>(0, n - 1)(rng_); }

ImVec2 Soak::inView() {
  const auto& v = d_.app->state().map_viewport;
  const float x0 = std::max(v[0], 410.f) + 10.f, x1 = GuiTestDriver::kWidth - 10.f;
  const float y1 = GuiTestDriver::kHeight - GuiTestDriver::kLogHeight - 10.f;
  return ImVec2(std::uniform_real_distribution<float>(x0, x1)(rng_), std::uniform_real_distribution<float>(20.f, y1)(rng_));
}

bool Soak::drawn(const std::string& widget) {
  // Hit boxes stay in the map after their widget is gone: clear them and draw one frame.
  d_.app->state().hit_boxes.clear();
  d_.frame();
  return d_.has(widget);
}

bool Soak::press(const std::string& widget) {
  if (!drawn(widget)) return false;
  d_.scrollTo(widget);
  // The driver scrolls with the mouse at (200, 300): over a child window that scrolls (a table)
  // the wheel moves that one, and a widget can stay below the panel's bottom, under the log. Then
  // the wheel over the main panel's own scroll bar (its right edge).
  const float bottom = d_.app->state().map_viewport[3] - 10.f;
  ImGuiIO& io = ImGui::GetIO();
  for (int i = 0; i < 80 && d_.has(widget) && (d_.box(widget)[1] <= 30.f || d_.box(widget)[3] >= bottom); ++i) {
    io.MouseWheel = d_.box(widget)[3] >= bottom ? -1.0f : 1.0f;
    io.MousePos = ImVec2(d_.app->state().map_viewport[0] - 5.f, 300.f);
    d_.frame();
    io.MouseWheel = 0;
    d_.frame();
  }
  return d_.click(widget);
}

// A finished job whose result the next frame applies counts as busy: it still changes the session.
bool Soak::noJobs() { return !d_.app->jobs().busy() && !d_.app->exporter().running(); }

void Soak::open() {
  ASSERT_TRUE(d_.app->openSession(folder_));
  d_.waitForClouds();
  opened_ = fingerprint(d_.app->session());
}

void Soak::scanLog() {
  const auto& log = d_.app->state().log;
  // Deque elements do not move when lines are added or the oldest dropped: walk back to the last seen.
  std::vector<const gui::LogLine*> fresh;
  for (auto it = log.rbegin(); it != log.rend() && &*it != last_log_; ++it) fresh.push_back(&*it);
  if (!log.empty()) last_log_ = &log.back();
  for (const gui::LogLine* line : fresh) {
    const std::string& t = line->text;
    if (t.rfind("started ", 0) == 0) ++counts.jobs_started;
    if (t.find(" done in ") != std::string::npos) ++counts.jobs_applied;
    if (t.find(" was cancelled") != std::string::npos) ++counts.jobs_cancelled;
    if (t.find("its result was not applied") != std::string::npos) ++counts.jobs_refused;
    if (t.find(" failed: ") != std::string::npos && t.rfind("autosave", 0) != 0) {
      ++counts.jobs_failed;
      std::printf("[gui soak] after \"%s\": %s\n", last_action.c_str(), t.c_str());  // what failed, and why
    }
    if (t.rfind("recovered the session", 0) == 0) ++counts.recovered;
  }
}

void Soak::checkConsistent() {
  const session::Session& s = d_.app->session();
  const gui::PanelState& st = d_.app->state();
  std::set<session::LoopId> ids;
  for (const auto& loop : s.loop_closures) {
    EXPECT_TRUE(ids.insert(loop.id).second) << last_action << ": loop id " << loop.id << " twice";
    EXPECT_NE(s.findScan(loop.from), nullptr) << last_action << ": loop " << loop.id;
    EXPECT_NE(s.findScan(loop.to), nullptr) << last_action << ": loop " << loop.id;
  }
  if (s.grid_data) {
    const auto& g = s.grid_data->grid;
    EXPECT_EQ(g.cells.size(), static_cast<std::size_t>(g.width) * static_cast<std::size_t>(g.height)) << last_action;
  }
  // Typed values stay in the widgets' ranges.
  EXPECT_GE(st.point_budget, 50000) << last_action;
  EXPECT_LE(st.point_budget, 20000000) << last_action;
  EXPECT_GE(st.point_size, 1.0f) << last_action;
  EXPECT_LE(st.point_size, 6.0f) << last_action;
  if (st.plan_motion) {
    EXPECT_GE(st.plan_time, 0.0) << last_action;
    EXPECT_LE(st.plan_time, st.plan_motion->total_time) << last_action;
  }
  EXPECT_TRUE(std::isfinite(st.plan_time)) << last_action;
  // The other typed values (brush radius 0-3 m, animation speed 0.1-100x, autosave 0-3600 s).
  EXPECT_GE(st.editor.brush_radius, 0.0f) << last_action;
  EXPECT_LE(st.editor.brush_radius, 3.0f) << last_action;
  EXPECT_GE(st.plan_speed, 0.1f) << last_action;
  EXPECT_LE(st.plan_speed, 100.0f) << last_action;
  EXPECT_GE(st.autosave_seconds, 0.0f) << last_action;
  EXPECT_LE(st.autosave_seconds, 3600.0f) << last_action;
}

void Soak::undoAllAndCompare() {
  cancelJob();  // if one runs: undo waits for it
  d_.waitForJob();
  // A stroke or polygon in progress is not an edit yet.
  d_.app->state().editor.tool = GridTool::Navigate;
  d_.tap(GLFW_KEY_ESCAPE);
  int undone = 0;
  for (; undone < 10000 && d_.app->stack().canUndo(); ++undone) d_.tap(GLFW_KEY_Z, /*ctrl=*/true);
  counts.undone = undone;
  EXPECT_FALSE(d_.app->stack().canUndo());
  EXPECT_EQ(fingerprint(d_.app->session()), opened_) << "undoing every edit since the last open";
}

void Soak::timePasses(int frames) {
  for (int i = 0; i < frames; ++i) {
    d_.frame();
    if (d_.app->jobs().running() || d_.app->state().plan_playing) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

std::string SoakCounts::summary() const {
  char text[1024];
  std::snprintf(text, sizeof text,
                "%d actions: %d jobs started (%d applied, %d cancelled, %d refused, %d failed), %d strokes, %d no-go polygons, "
                "%d values typed, %d loops added, %d reopens, %d recoveries, %d edits undone at the end; workbench %d, measure %d, "
                "visibility %d, crops %d (%d selected, %d deleted, %d deletions undone), exports %d (map %d, poses %d, grid %d, "
                "plan %d; %d cancelled), overlays %d, backup prompts %d",
                actions, jobs_started, jobs_applied, jobs_cancelled, jobs_refused, jobs_failed, strokes, polygons, typed,
                loops_added, reopened, recovered, undone, workbench, measured, visibility, crops, crop_selections, crops_deleted,
                crops_undone, exports(), exports_map, exports_poses, exports_grid, exports_plan, exports_cancelled, overlays, backups);
  return text;
}

// Weights out of 64: clicks and time most, reopen, recover and the backup prompt least (they cost a
// reload); 18 to 24 are the tools of #18, 25 is time passing.
const std::array<int, 26> kActionWeights = {4, 2, 2, 2, 2, 2, 4, 2, 2, 2, 3, 2, 4, 2, 4, 2, 1, 1, 4, 2, 2, 4, 4, 2, 1, 2};
// As they were before the crop boxes were aimed at drawn points (workbench 5, crop 3, export 3,
// time 3): the seeds that found something replay the actions that found it.
const std::array<int, 26> kActionWeightsBeforeCropAim = {4, 2, 2, 2, 2, 2, 4, 2, 2, 2, 3, 2, 4, 2, 4, 2, 1, 1, 5, 2, 2, 3, 3, 2, 1, 3};

void Soak::randomAction() {
  static const char* steps[] = {"posegraph", "posegraph", "refine", "plan", "plan", "flatten", "loops", "odometry"};
  static const char* buttons[] = {"accept", "reject", "delete", "align", "align"};
  int r = pick(64), action = 0;
  const auto& weights = weights_ == ActionWeights::BeforeCropAim ? kActionWeightsBeforeCropAim : kActionWeights;
  while (r >= weights[action]) r -= weights[action++];
  ++counts.actions;
  switch (action) {
    case 0: last_action = "click"; clickAnyWidget(); break;
    case 1: last_action = "key"; tapKey(); break;
    case 2: last_action = "undo"; undoOrRedo(true); break;
    case 3: last_action = "redo"; undoOrRedo(pick(3) != 0); break;
    case 4: last_action = "pick"; pickInView(); break;
    case 5: last_action = "orbit/zoom"; orbitOrZoom(); break;
    case 6: {
      const std::string step = steps[pick(static_cast<int>(std::size(steps)))];
      last_action = "run " + step;
      // One run in three is cancelled: posegraph and refine then wait until it reaches them.
      const bool cancel = pick(3) == 0;
      if (cancel) setStepDelay(30000);
      runStep(step);
      if (cancel) {
        timePasses(pick(4));
        cancelJob();
        setStepDelay(2000);
      }
      break;
    }
    case 7: last_action = "cancel"; cancelJob(); break;
    case 8: {
      const std::string step = pick(3) == 0 ? "refine" : "odometry";  // the draws of the kept seeds
      last_action = "stroke during " + step;
      strokeDuringJob(step);
      break;
    }
    case 9: last_action = "add loop"; addLoopByPicks(); break;
    case 10: {
      const std::string button = buttons[pick(static_cast<int>(std::size(buttons)))];
      last_action = "loop " + button;
      if (selectLoop(pick(16))) loopButton(button);
      break;
    }
    case 11: last_action = "typed value"; typeExtremeValue(); break;
    case 12: last_action = "stroke"; paintStroke(); break;
    case 13: last_action = "no-go polygon"; noGoPolygon(); break;
    case 14: last_action = "plan animation"; planAnimation(); break;
    case 15: last_action = "view"; switchView(); break;
    case 16: last_action = "reopen"; reopen(); break;
    case 17: last_action = "recover"; recoverAutosave(); break;
    case 18: last_action = "workbench"; loopWorkbench(); break;
    case 19: last_action = "measure"; measure(); break;
    case 20: last_action = "scan visibility"; scanVisibility(); break;
    case 21: last_action = "crop"; crop(); break;
    case 22: last_action = "export"; exportPart(); break;
    case 23: last_action = "overlay"; overlayToggle(); break;
    case 24: last_action = "backup prompt"; backupPrompt(); break;
    default: last_action = "time passes"; timePasses(1 + pick(6)); break;
  }
  scanLog();
}

}  // namespace mapstation::test::soak
