#include "gui_soak_actions.hpp"

#include <gtest/gtest.h>
#include <imgui.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <chrono>
#include <set>
#include <thread>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include "gui_test_session.hpp"
#include "mapstation/gui/map_editor.hpp"
#include "mapstation/gui/step_panels.hpp"
#include "mapstation/io/grid_map_io.hpp"
#include "mapstation/mapping/grid_diff.hpp"
#include "mapstation/session/session_parts.hpp"
#include "test_data.hpp"

namespace mapstation::test::soak {
namespace {

using gui::GridTool;
using gui::View;

// A 64-bit FNV-1a of bytes: cells compared without keeping them as text.
std::uint64_t hashBytes(const void* data, std::size_t n, std::uint64_t h = 1469598103934665603ull) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 1099511628211ull;
  return h;
}

void appendPose(std::string& text, const std::optional<session::Pose3>& pose) {
  if (!pose) {
    text += "-,";
    return;
  }
  char buf[96];
  const Eigen::Vector3d t = pose->translation();
  std::snprintf(buf, sizeof buf, "%.9f %.9f %.9f %.9f,", t.x(), t.y(), t.z(), pose->rotation()(0, 1));
  text += buf;
}

// A real step that first waits `delay_ms` (cancellable, reporting progress): on the soak's small
// session posegraph and refine end in a few milliseconds, before a stroke or a Cancel could reach
// them; the operator's 28 s refine could be cancelled and refused.
std::atomic<int> g_step_delay_ms{2000};

class DelayedStep : public pipeline::Step {
 public:
  DelayedStep(std::unique_ptr<pipeline::Step> step, int delay_ms) : step_(std::move(step)), delay_ms_(delay_ms) {}
  std::string name() const override { return step_->name(); }
  nlohmann::json options() const override { return step_->options(); }
  pipeline::StepResult run(const session::Session& snapshot, pipeline::Progress& progress) override {
    for (int waited = 0; waited < delay_ms_; waited += 10) {
      pipeline::throwIfCancelled(progress);
      progress.report(0.0, "waiting (soak delay)");
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return step_->run(snapshot, progress);
  }

 private:
  std::unique_ptr<pipeline::Step> step_;
  int delay_ms_;
};

}  // namespace

pipeline::StepRegistry soakRegistry() {
  pipeline::StepRegistry registry = withSlowOdometry(pipeline::StepRegistry::standard(), SlowOdometry{40, 15, 0.01});
  const pipeline::StepRegistry standard = pipeline::StepRegistry::standard();
  for (const std::string step : {"posegraph", "refine"}) {
    registry.implement(
        step, [standard, step](const nlohmann::json& options) { return std::make_unique<DelayedStep>(standard.create(step, options), g_step_delay_ms.load()); },
        standard.optionSpecs(step));
  }
  return registry;
}

std::filesystem::path makeSoakSession(const std::string& name) {
  const auto dir = freshTempDir(name);
  makeGuiTestSession(dir, 6, 3, [&dir](session::Session& s) {
    // Sideways steps of different sizes: no loop line (from scan 0) runs through another scan.
    const double wander[] = {0.0, 0.6, -0.5, 0.4, -0.7, 0.8};
    for (auto& scan : s.scans) scan.odometry->translation().y() = wander[scan.id % 6];
    geometry::OccupancyGrid grid(160, 120, 0.1, geometry::Occupancy::Free);
    grid.origin_x = -4.0;
    grid.origin_y = -6.0;
    for (int x = 0; x < grid.width; ++x) grid.at(x, 20) = geometry::Occupancy::Occupied;
    std::filesystem::create_directories(dir / "map");
    io::writeGridMap(dir / "map" / "grid.yaml", grid);
    s.grid_map = "map/grid.yaml";
    s.settings["posegraph"] = {{"init", "poses"}};
    s.settings["refine"] = {{"max_iterations", 3}, {"quality", false}};
    s.settings["plan"] = {{"time_limit", 0.5}, {"radius", 0.4}, {"generations", 20}};
  });
  return dir;
}

void setStepDelay(int milliseconds) { g_step_delay_ms.store(milliseconds); }

std::string SoakCounts::summary() const {
  char text[768];
  std::snprintf(text, sizeof text,
                "%d actions: %d jobs started (%d applied, %d cancelled, %d refused, %d failed), %d strokes, %d no-go polygons, "
                "%d values typed, %d loops added, %d reopens, %d recoveries, %d edits undone at the end; workbench %d, measure %d, "
                "visibility %d, crops %d (%d deleted), exports %d, overlays %d, backup prompts %d",
                actions, jobs_started, jobs_applied, jobs_cancelled, jobs_refused, jobs_failed, strokes, polygons, typed,
                loops_added, reopened, recovered, undone, workbench, measured, visibility, crops, crops_deleted, exports, overlays, backups);
  return text;
}

std::string fingerprint(const session::Session& s) {
  std::string text;
  for (const auto& loop : s.loop_closures) {
    text += std::to_string(loop.id) + ":" + std::to_string(static_cast<int>(loop.status)) + ":";
    appendPose(text, loop.measurement);
  }
  text += "|";
  for (const auto& scan : s.scans) {
    appendPose(text, scan.odometry);
    appendPose(text, scan.optimized);
    appendPose(text, scan.refined);
  }
  text += "|grid " + s.grid_map;
  if (s.grid_data) {
    const auto& g = s.grid_data->grid;
    text += " " + std::to_string(g.width) + "x" + std::to_string(g.height) + " " +
            std::to_string(hashBytes(g.cells.data(), g.cells.size() * sizeof(g.cells[0]))) + " nogo " +
            std::to_string(s.grid_data->nogo.count());
  }
  text += "|plan " + s.plan + " " + (s.plan_data ? std::to_string(hashBytes(s.plan_data->csv.data(), s.plan_data->csv.size())) : "-");
  text += "|" + s.settings.dump();
  // The crop edits (#18): each deletion's scan, outline and depths.
  text += "|deleted";
  for (const auto& d : s.point_deletions) {
    char buf[64];
    std::snprintf(buf, sizeof buf, " %lld:%zu:%.6f:%.6f", static_cast<long long>(d.scan), d.outline.size(), d.depth_min, d.depth_max);
    text += buf;
    for (const auto& p : d.outline) text += std::to_string(hashBytes(p.data(), sizeof(double) * 2) % 1000003);
  }
  return text;
}

Soak::Soak(GuiTestDriver& driver, std::filesystem::path folder, std::uint32_t seed)
    : d_(driver), folder_(std::move(folder)), rng_(seed) {}

int Soak::pick(int n) { return std::uniform_int_distribution<int>(0, n - 1)(rng_); }

ImVec2 Soak::inView() {
  const auto& v = d_.app->state().map_viewport;
  const float x0 = std::max(v[0], 410.f) + 10.f, x1 = GuiTestDriver::kWidth - 10.f;
  const float y1 = GuiTestDriver::kHeight - GuiTestDriver::kLogHeight - 10.f;
  return ImVec2(std::uniform_real_distribution<float>(x0, x1)(rng_), std::uniform_real_distribution<float>(20.f, y1)(rng_));
}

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

bool Soak::drawn(const std::string& widget) {
  // Hit boxes stay in the map after their widget is gone: clear them and draw one frame.
  d_.app->state().hit_boxes.clear();
  d_.frame();
  return d_.has(widget);
}

void Soak::openSectionOf(const std::string& step) {
  if (step == "loops" || step == "align") return;  // the Loop closures panel is open by default
  if (!drawn(step + "/run")) {
    if (step == "odometry") {
      d_.openSection("odometry");
    } else if (d_.has("header/" + step)) {
      d_.scrollTo("header/" + step);
      d_.click("header/" + step);
    }
  }
}

bool Soak::runStep(const std::string& step) {
  openSectionOf(step);
  if (!drawn(step + "/run")) return false;
  d_.scrollTo(step + "/run");
  const std::uint64_t run = d_.app->jobs().progress().run;
  if (!d_.click(step + "/run")) return false;
  return d_.app->jobs().progress().run != run;
}

void Soak::cancelJob() {
  if (!d_.app->jobs().running()) return;
  press("job/cancel");
  if (std::getenv("MAPSTATION_GUI_TEST_VERBOSE")) {
    const auto b = d_.box("job/cancel");
    std::printf("cancel: box %.0f,%.0f-%.0f,%.0f, requested %d, running %d\n", b[0], b[1], b[2], b[3],
                d_.app->jobs().progress().cancel_requested, d_.app->jobs().running());
  }
}

void Soak::ensureGridView() {
  gui::PanelState& st = d_.app->state();
  if (st.view == View::Graph || st.view == View::Loops) d_.tap(GLFW_KEY_4);
}

bool Soak::press(const std::string& widget) {
  if (!drawn(widget)) return false;
  d_.scrollTo(widget);
  return d_.click(widget);
}

void Soak::paintStroke(std::optional<GridTool> with) {
  if (!d_.app->mapEditor().grid()) return;
  ensureGridView();
  // The Map section's tool buttons when they are drawn, else the tool as the panel sets it.
  static const GridTool tools[] = {GridTool::Obstacle, GridTool::Obstacle, GridTool::Free,      GridTool::Unknown,
                                   GridTool::Restore,  GridTool::NoGoBrush, GridTool::NoGoEraser};
  const GridTool tool = with ? *with : tools[pick(static_cast<int>(std::size(tools)))];
  const std::string button = std::string("editor/tool/") + gui::gridToolName(tool);
  if (pick(2) && drawn(button)) {
    d_.scrollTo(button);
    d_.click(button);
  }
  d_.app->state().editor.tool = tool;
  if (pick(3) == 0) d_.app->state().editor.brush_radius = 0.05f * static_cast<float>(1 + pick(40));
  std::vector<Eigen::Vector2d> path;
  Eigen::Vector2d p(std::uniform_real_distribution<double>(-3.0, 11.0)(rng_), std::uniform_real_distribution<double>(-5.5, 5.5)(rng_));
  for (int i = 0, n = 2 + pick(5); i < n; ++i) {
    path.push_back(p);
    p += Eigen::Vector2d(std::uniform_real_distribution<double>(-1.5, 1.5)(rng_), std::uniform_real_distribution<double>(-1.5, 1.5)(rng_));
  }
  d_.stroke(path);
  if (std::getenv("MAPSTATION_GUI_TEST_VERBOSE")) {
    const ImVec2 px = d_.pixelOf(path.front().x(), path.front().y());
    std::printf("stroke %s from %.1f,%.1f (pixel %.0f,%.0f), view %d, capture %d, undo '%s'\n", gui::gridToolName(tool), path.front().x(),
                path.front().y(), px.x, px.y, static_cast<int>(d_.app->state().view), ImGui::GetIO().WantCaptureMouse,
                d_.app->stack().canUndo() ? d_.app->stack().undoLabel().c_str() : "");
  }
  ++counts.strokes;
  if (pick(2)) d_.app->state().editor.tool = GridTool::Navigate;
}

void Soak::noGoPolygon() {
  if (!d_.app->mapEditor().grid()) return;
  ensureGridView();
  d_.app->state().editor.tool = GridTool::NoGoPolygon;
  const Eigen::Vector2d c(std::uniform_real_distribution<double>(-2.0, 10.0)(rng_), std::uniform_real_distribution<double>(-4.0, 4.0)(rng_));
  const int n = 1 + pick(6);
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * M_PI * i / n, r = 0.5 + 0.2 * pick(6);
    d_.clickAt(d_.pixelOf(c.x() + r * std::cos(a), c.y() + r * std::sin(a)));
  }
  switch (pick(3)) {
    case 0: d_.key(GLFW_KEY_ENTER); break;  // closes it when it has three vertices
    case 1: d_.key(GLFW_KEY_ESCAPE); break;
    default:
      if (drawn("editor/close_polygon")) d_.clickAt(d_.centre("editor/close_polygon"));
      break;
  }
  ++counts.polygons;
  if (pick(2)) d_.app->state().editor.tool = GridTool::Navigate;
}

void Soak::refuseJob(const std::string& step) {
  if (d_.app->jobs().running() || !d_.app->mapEditor().grid()) return;
  if (!runStep(step)) return;
  // A grid stroke is the one edit the GUI takes while a job runs: the result comes back stale.
  paintStroke(GridTool::Obstacle);
  d_.waitForJob();
}

void Soak::addLoopByPicks() {
  const int n = static_cast<int>(d_.app->session().scans.size());
  addLoopBetween(pick(n), pick(n));
}

bool Soak::addLoopBetween(int a, int b) {
  gui::PanelState& st = d_.app->state();
  if (!st.adding_loop && drawn("loops/add")) {
    d_.scrollTo("loops/add");
    d_.click("loops/add");
  }
  const std::size_t loops = d_.app->session().loop_closures.size();
  // A click on the odometry edge a third of the way from each scan to its neighbour: the nearer
  // end of an edge is the scan picked (a click on the scan itself can hit a loop ending there).
  const auto& scans = d_.app->session().scans;
  auto pixel = [&](std::size_t i) {
    const auto pose = scans[i].bestPose();
    const Eigen::Vector3f at = pose ? Eigen::Vector3f(pose->translation().cast<float>()) : Eigen::Vector3f::Zero();
    return gui::worldToPixels(d_.app->camera(), GuiTestDriver::kWidth, GuiTestDriver::kHeight, at);
  };
  for (const int index : {a, b}) {
    if (!st.adding_loop || scans.size() < 2) break;
    const std::size_t i = static_cast<std::size_t>(index) % scans.size();
    const std::size_t j = i + 1 < scans.size() ? i + 1 : i - 1;
    const Eigen::Vector2f px = pixel(i) + 0.3f * (pixel(j) - pixel(i));
    d_.clickAt(ImVec2(px.x(), px.y()));
    if (std::getenv("MAPSTATION_GUI_TEST_VERBOSE")) {
      std::printf("add loop: scan %d at %.0f,%.0f, %zu picked, adding %d\n", index, px.x(), px.y(), st.add_loop_picks.size(), st.adding_loop);
    }
  }
  if (d_.app->session().loop_closures.size() <= loops) {
    if (std::getenv("MAPSTATION_GUI_TEST_VERBOSE")) {
      for (const auto& line : d_.app->state().log) std::printf("log: %s\n", line.text.c_str());
    }
    return false;
  }
  ++counts.loops_added;
  return true;
}

bool Soak::selectLoop(int index) {
  const auto& loops = d_.app->session().loop_closures;
  if (loops.empty()) return false;
  d_.app->state().loop_filter = 0;
  d_.frame();
  const std::string row = "loops/row/" + std::to_string(loops[static_cast<std::size_t>(index) % loops.size()].id);
  if (!drawn(row)) return false;
  d_.scrollTo(row);
  d_.click(row);
  return true;
}

void Soak::loopButton(const std::string& button) {
  const std::string widget = "loops/" + button;
  if (!drawn(widget)) return;
  d_.scrollTo(widget);
  d_.click(widget);
}

void Soak::typeInto(const std::string& widget, const std::string& text) {
  if (!drawn(widget)) return;
  d_.scrollTo(widget);
  if (std::getenv("MAPSTATION_GUI_TEST_VERBOSE")) std::printf("type %s into %s\n", text.c_str(), widget.c_str());
  ImGuiIO& io = ImGui::GetIO();
  io.MousePos = d_.centre(widget);
  d_.frame();
  io.KeyCtrl = true;
  io.MouseDown[0] = true;
  d_.frame();
  io.MouseDown[0] = false;
  d_.frame();
  io.KeyCtrl = false;
  // The text field starts with its value selected: the typed text replaces it.
  for (const char ch : text) {
    io.AddInputCharacter(static_cast<unsigned>(ch));
    if (pick(3) == 0) d_.frame();
  }
  d_.frame();
  io.KeysDown[GLFW_KEY_ENTER] = true;
  d_.frame();
  io.KeysDown[GLFW_KEY_ENTER] = false;
  d_.frame();
  ++counts.typed;
}

void Soak::typeExtremeValue() {
  static const char* values[] = {"150000", "7000000", "0", "-1", "999999999999", "1e30", "-1e30", "nan", "inf", "50", "3", "1"};
  const std::string value = values[pick(static_cast<int>(std::size(values)))];
  static const char* widgets[] = {"view/point_budget", "view/point_size", "plan/time", "plan/speed", "editor/radius"};
  const std::string widget = widgets[pick(static_cast<int>(std::size(widgets)))];
  if (!drawn(widget)) {
    if (widget.rfind("view/", 0) == 0 && d_.has("header/view")) d_.click("header/view");
    if (widget.rfind("plan/", 0) == 0) openSectionOf("plan");
    if (widget.rfind("editor/", 0) == 0) openSectionOf("flatten");
  }
  typeInto(widget, value);
}

void Soak::planAnimation() {
  openSectionOf("plan");
  if (!drawn("plan/play") || !d_.app->state().plan_motion) {
    timePasses(1);
    return;
  }
  switch (pick(6)) {
    case 0:
    case 1: d_.scrollTo("plan/play"); d_.click("plan/play"); break;  // Play / Pause
    case 2: d_.scrollTo("plan/restart"); d_.click("plan/restart"); break;
    case 3: {  // seek: a click somewhere on the time slider
      d_.scrollTo("plan/time");
      const auto b = d_.box("plan/time");
      d_.clickAt(ImVec2(b[0] + std::uniform_real_distribution<float>(0.f, 1.f)(rng_) * (b[2] - b[0]), 0.5f * (b[1] + b[3])));
      break;
    }
    case 4: typeInto("plan/speed", pick(2) ? "50" : "100"); break;
    default: d_.scrollTo("plan/show_robot"); d_.click("plan/show_robot"); break;
  }
  timePasses(1 + pick(10));
}

void Soak::switchView() {
  if (pick(2)) {
    d_.tap(GLFW_KEY_1 + pick(5));
  } else {
    d_.app->state().coloring = static_cast<gui::PointColoring>(pick(4));  // the colour combo's choice
    d_.frame();
  }
}

void Soak::clickAnyWidget() {
  // Widgets worth clicking (prefixes of hit-box names); never quit, open, save or save as.
  static const std::vector<std::string> clickable = {
      "loops/",   "session/undo", "session/redo", "session/scans", "session/scan/", "view/",     "header/",
      "job/",     "odometry/",    "posegraph/",   "refine/",       "flatten/",      "plan/",     "editor/",
      "recover/", "close/cancel", "close/discard", "help/"};
  std::vector<std::string> names;
  for (const auto& [name, box] : d_.app->state().hit_boxes) {
    for (const auto& prefix : clickable) {
      if (name.rfind(prefix, 0) == 0) {
        names.push_back(name);
        break;
      }
    }
  }
  if (names.empty()) return;
  const std::string name = names[static_cast<std::size_t>(pick(static_cast<int>(names.size())))];
  last_action += " " + name;
  d_.clickAt(d_.centre(name));  // where the last frame drew it, scrolled into view or not
}

void Soak::tapKey() {
  static const int keys[] = {GLFW_KEY_1, GLFW_KEY_2, GLFW_KEY_3, GLFW_KEY_4, GLFW_KEY_5,      GLFW_KEY_T,
                             GLFW_KEY_F, GLFW_KEY_A, GLFW_KEY_R, GLFW_KEY_ESCAPE, GLFW_KEY_F1, GLFW_KEY_ENTER};
  d_.tap(keys[pick(static_cast<int>(std::size(keys)))]);
}

void Soak::undoOrRedo(bool undo) { d_.tap(undo ? GLFW_KEY_Z : GLFW_KEY_Y, /*ctrl=*/true); }

void Soak::pickInView() { d_.clickAt(inView()); }

void Soak::orbitOrZoom() {
  ImGuiIO& io = ImGui::GetIO();
  io.MousePos = inView();
  d_.frame();
  if (pick(2)) {
    io.MouseWheel = pick(2) ? 1.f : -1.f;
    d_.frame();
    io.MouseWheel = 0.f;
  } else {
    const int button = pick(3);
    io.MouseDown[button] = true;
    const float dx = static_cast<float>(pick(41) - 20), dy = static_cast<float>(pick(21) - 10);
    for (int i = 0; i < 4; ++i) {
      io.MousePos.x += dx;
      io.MousePos.y += dy;
      d_.frame();
    }
    io.MouseDown[button] = false;
  }
  d_.frame();
}

void Soak::reopen() {
  if (d_.app->jobs().running() && pick(2)) cancelJob();
  // The Session panel's Open... (the file dialog starts at the folder typed, its Open takes it):
  // with unsaved edits it asks first (Discard, or Cancel and stay).
  d_.app->state().open_path = folder_.string();
  if (!drawn("session/open_dialog")) return;
  d_.scrollTo("session/open_dialog");
  d_.click("session/open_dialog");
  d_.click("filedialog/ok");
  d_.frames(2);
  if (d_.app->state().close_prompt) {
    const bool discard = pick(3) != 0;
    d_.click(discard ? "close/discard" : "close/cancel");
    d_.frames(2);
    if (!discard) return;
  }
  ++counts.reopened;
  d_.waitForClouds();
  expectOpenedDisplay();
  opened_ = fingerprint(d_.app->session());
}

void Soak::recoverAutosave() {
  gui::GuiApp& app = *d_.app;
  if (!app.hasUnsavedChanges()) paintStroke(GridTool::Obstacle);
  if (!app.hasUnsavedChanges()) return;
  // The autosave written (at once), then the session opened anew as after a crash.
  app.state().autosave = true;
  const float seconds = app.state().autosave_seconds;
  app.state().autosave_seconds = 0.f;
  d_.frames(2);
  app.autosaver().wait();
  d_.frames(1);
  app.state().autosave_seconds = seconds;
  if (app.jobs().running() && pick(2)) cancelJob();
  if (!app.openSession(folder_)) return;
  d_.waitForClouds();
  ++counts.reopened;
  expectOpenedDisplay();
  opened_ = fingerprint(app.session());
  if (!app.state().recover_prompt) return;
  static const char* answers[] = {"recover/recover", "recover/recover", "recover/discard", "recover/later"};
  const std::string answer = answers[pick(4)];
  last_action += " " + answer;
  d_.click(answer);
  d_.frames(2);
  if (answer == "recover/recover") {
    d_.waitForClouds();
    // What undoing everything must give back: the session as saved when the recovered state is
    // an undoable change on top of it, else the recovered state itself.
    if (!app.stack().canUndo()) opened_ = fingerprint(app.session());
  }
}

void Soak::timePasses(int frames) {
  for (int i = 0; i < frames; ++i) {
    d_.frame();
    if (d_.app->jobs().running() || d_.app->state().plan_playing) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

void Soak::randomAction() {
  static const char* steps[] = {"posegraph", "posegraph", "refine", "plan", "plan", "flatten", "loops", "odometry"};
  static const char* buttons[] = {"accept", "reject", "delete", "align", "align"};
  // Weights out of 64: clicks and time most, reopen, recover and the backup prompt least (they
  // cost a reload); 19 to 25 are the tools of #18.
  static const int weights[] = {4, 2, 2, 2, 2, 2, 4, 2, 2, 2, 3, 2, 4, 2, 4, 2, 1, 1, 5, 2, 2, 3, 3, 2, 1, 3};
  int r = pick(64), action = 0;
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
      const std::string step = pick(3) == 0 ? "refine" : "odometry";
      last_action = "refuse " + step;
      refuseJob(step);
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
