// The whole operator workflow in the headless GUI on a real session: the BALM keyframes
// (../shared/data/lidar/balm_realworld_30_59, 30 deskewed scans + their LIO poses, no IMU) made
// into a session the way `mapstation new` does, then driven only through the panels' buttons
// (synthetic ImGui 1.86 input on the recorded hit boxes): odometry (LiDAR-only), propose loops,
// accept one (or add one by two picks), Align it, pose graph, refine, flatten, one brush stroke,
// plan, Ctrl+S; the saved folder is read back at the end.
// MAPSTATION_BALM_SCREENSHOT=file.png writes the final window.
#include <gtest/gtest.h>
#include <imgui.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <thread>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>  // key numbers (the headless platform maps keys like the GLFW backend)

#include "gui_test_driver.hpp"
#include "mapstation/session/session_parts.hpp"
#include "mapstation/gui/map_editor.hpp"
#include "mapstation/gui/pick_id.hpp"
#include "mapstation/io/grid_map_io.hpp"
#include "mapstation/mapping/grid_edits.hpp"
#include "mapstation/session/new_session.hpp"
#include "test_data.hpp"

namespace mapstation::gui {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using session::LoopStatus;

constexpr float kPanelW = 400.f, kLogH = test::GuiTestDriver::kLogHeight;

double secondsSince(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

struct StepRow {
  std::string step;
  double seconds = 0;
  int frames = 0;
  double max_frame_ms = 0;
  double median_frame_ms = 0;
  std::string note;
};

// The shared driver (a click scrolls the main panel to its widget first, as the operator does)
// plus what the workflow records: the errors logged since the last look and a row of timings per
// step.
struct Driver : test::GuiTestDriver {
  std::size_t log_checked = 0;
  std::vector<StepRow> rows;

  Driver() : GuiTestDriver(test::guiTestPipeline(), test::ClickScroll::IntoPanel) {}

  // Types the parameters into the step's text field and presses "Apply parameters".
  void applyParameters(const std::string& step, const nlohmann::json& parameters) {
    ASSERT_TRUE(openSection(step));
    app->state().options_text[step] = parameters.dump();
    const std::size_t undo_before = app->stack().size();
    ASSERT_TRUE(click(step + "/apply"));
    ASSERT_FALSE(app->state().options_error.count(step)) << step << ": " << app->state().options_error[step];
    EXPECT_EQ(app->stack().size(), undo_before + 1) << "applying the " << step << " parameters is one undoable edit";
  }
  // Every error line logged since the last call, one per line ("" when none).
  std::string newErrors() {
    std::string errors;
    const auto& log = app->state().log;
    for (std::size_t i = log_checked; i < log.size(); ++i) {
      if (log[i].level == LogLevel::Error) errors += log[i].text + "\n";
    }
    log_checked = log.size();
    return errors;
  }
  std::string logTail(std::size_t n = 8) {
    std::string out;
    const auto& log = app->state().log;
    for (std::size_t i = log.size() > n ? log.size() - n : 0; i < log.size(); ++i) out += "  " + log[i].text + "\n";
    return out;
  }
  // Presses "<step>/run" and keeps drawing frames until the job ends: progress must advance and
  // frames keep coming while it runs.
  void runStep(const std::string& step, double timeout_s) {
    if (step != "loops") {
      ASSERT_TRUE(openSection(step));
    }
    StepRow row;
    row.step = step;
    const std::uint64_t run_before = app->jobs().progress().run;
    const auto t0 = Clock::now();
    ASSERT_TRUE(click(step + "/run"));
    ASSERT_NE(app->jobs().progress().run, run_before) << step << " did not start:\n" << logTail();
    std::vector<double> fractions, frame_ms;
    std::uint64_t reports_first = app->jobs().progress().reports, reports_last = reports_first;
    while (app->jobs().running()) {
      ASSERT_LT(secondsSince(t0), timeout_s) << step << " still running after " << timeout_s << " s ("
                                             << app->jobs().progress().text << ")";
      const double ms = frame();
      ++row.frames;
      row.max_frame_ms = std::max(row.max_frame_ms, ms);
      frame_ms.push_back(ms);
      const TaskProgress p = app->jobs().progress();
      fractions.push_back(p.fraction);
      if (ms > 250.0) {
        const FrameStats& f = app->lastFrame();
        std::printf("[balm workflow] %s: frame #%d took %.0f ms (job at %.0f %%: %s; render %s, %zu layers uploaded, "
                    "%zu of %zu points)\n",
                    step.c_str(), row.frames, ms, 100.0 * p.fraction, p.text.c_str(), f.reused ? "reused" : "drawn",
                    f.layers_uploaded, f.points_drawn, f.points_total);
      }
      reports_last = p.reports;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    frames(3);  // the UI thread takes the result and pushes its command
    row.seconds = secondsSince(t0);
    if (!frame_ms.empty()) {
      const auto slowest = std::max_element(frame_ms.begin(), frame_ms.end()) - frame_ms.begin();
      std::vector<double> sorted = frame_ms;
      std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
      row.median_frame_ms = sorted[sorted.size() / 2];
      std::printf("[balm workflow] %s: slowest frame is #%td of %zu\n", step.c_str(), slowest + 1, frame_ms.size());
    }
    if (row.frames >= 10) {
      EXPECT_GT(reports_last, reports_first) << step << ": no progress report while " << row.frames << " frames were drawn";
      EXPECT_GE(fractions.back(), fractions.front()) << step << ": progress went back";
    }
    if (row.frames > 0) {
      // Frames keep coming: none of them waits for the job (generous for llvmpipe on 2 busy cores).
      EXPECT_LT(row.max_frame_ms, 2500.0) << step << ": a frame took " << row.max_frame_ms << " ms while the job ran";
    }
    const std::string errors = newErrors();
    EXPECT_EQ(errors, "") << "GUI step '" << step << "' logged errors:\n" << errors;
    row.note = app->state().last_summary.count(step) ? app->state().last_summary[step] : "";
    std::printf("[balm workflow] %s: %.1f s, %d frames, max frame %.0f ms: %s\n", step.c_str(), row.seconds, row.frames,
                row.max_frame_ms, row.note.c_str());
    rows.push_back(row);
  }
  void loadClouds(double timeout_s) {
    const auto t0 = Clock::now();
    StepRow row;
    row.step = "load clouds";
    const test::FramesDrawn waited = waitForClouds(timeout_s);
    frames(1);
    row.frames = waited.frames;
    row.max_frame_ms = waited.max_frame_ms;
    row.seconds = secondsSince(t0);
    rows.push_back(row);
  }
  void printTable() const {
    std::printf("\n%-12s %8s %8s %14s %14s\n", "step", "wall s", "frames", "max frame ms", "median ms");
    for (const auto& r : rows) {
      char median[32] = "-";
      if (r.median_frame_ms > 0) std::snprintf(median, sizeof median, "%.0f", r.median_frame_ms);
      std::printf("%-12s %8.1f %8d %14.0f %14s\n", r.step.c_str(), r.seconds, r.frames, r.max_frame_ms, median);
    }
    std::printf("\n");
  }
};

// Pick-buffer pixels of every scan vertex (graph view) right of the panel and above the log.
std::map<session::ScanId, ImVec2> vertexPixels(const Renderer& r) {
  std::map<session::ScanId, ImVec2> found;
  for (int y = 20; y < r.height() - static_cast<int>(kLogH) - 5; y += 2) {
    for (int x = static_cast<int>(kPanelW) + 10; x < r.width(); x += 2) {
      const Pick p = r.pick(x, y);
      if (p.kind == PickKind::Vertex && !found.count(p.id)) found[p.id] = ImVec2(static_cast<float>(x), static_cast<float>(y));
    }
  }
  return found;
}

TEST(BalmWorkflow, TheWholeOperatorWorkflowInTheGui) {
  MAPSTATION_SHARED_DATA_OR_SKIP(balm, "lidar/balm_realworld_30_59");
  const auto t_all = Clock::now();
  const fs::path dir = test::freshTempDir("gui_balm_workflow") / "session";

  // 1. The session as `mapstation new DIR --scans 'balm/*.pcd' --poses balm/alidarPose.csv
  //    --pose-index-from-name` makes it (app/cmd_new.cpp calls the same function).
  session::NewSessionOptions options;
  options.session_dir = dir;
  options.scans = (balm / "*.pcd").string();
  options.poses = balm / "alidarPose.csv";
  options.pose_matching.pose_index_from_name = true;
  ASSERT_EQ(options.validate(), "");
  const session::NewSessionResult created = session::createNewSession(options);
  std::printf("%s", created.summary().c_str());
  ASSERT_EQ(created.session.scans.size(), 30u);
  ASSERT_TRUE(created.session.imu_file.empty());
  for (const auto& scan : created.session.scans) ASSERT_TRUE(scan.initial) << "scan " << scan.id << " has no LIO pose";

  Driver d;
  // 2. Open it.
  ASSERT_TRUE(d.app->openSession(dir)) << d.logTail();
  d.loadClouds(120);
  ASSERT_EQ(d.app->clouds().size(), 30u) << d.logTail();
  EXPECT_GT(d.app->lastFrame().points_drawn, 0u);
  EXPECT_EQ(d.newErrors(), "");
  const auto& s = d.app->session();
  const session::ScanId first = s.scans.front().id, last = s.scans.back().id;

  // Odometry: the LIO poses are only the initial estimate and the pose graph needs odometry
  // edges, so the operator runs it; there is no IMU, so LiDAR-only (said explicitly).
  d.applyParameters("odometry", {{"mode", "lidar-only"}});
  d.runStep("odometry", 150);
  for (const auto& scan : s.scans) ASSERT_TRUE(scan.odometry) << "odometry: scan " << scan.id << " has no odometry pose";
  ASSERT_GE(s.edges.size(), s.scans.size() - 1) << "odometry: no odometry edges";
  {  // It tracks the LIO poses (the README's path is 12.9 m).
    const Eigen::Vector3d lio = s.scans.back().initial->translation() - s.scans.front().initial->translation();
    const Eigen::Vector3d odo = s.scans.back().odometry->translation() - s.scans.front().odometry->translation();
    EXPECT_NEAR(odo.norm(), lio.norm(), 0.5) << "odometry end-to-end distance vs LIO";
  }

  // Propose loops.
  const std::size_t loops_before = s.loop_closures.size();
  d.runStep("loops", 120);
  const std::size_t proposed = s.countLoops(LoopStatus::Proposed);
  std::printf("[balm workflow] loops proposed: %zu\n", proposed);
  session::LoopId loop_id = -1;
  if (proposed > 0) {
    // The proposal with the best fitness.
    const session::LoopClosure* best = nullptr;
    for (const auto& l : s.loop_closures) {
      if (l.status == LoopStatus::Proposed && (!best || l.fitness > best->fitness)) best = &l;
    }
    loop_id = best->id;
    d.rows.back().note = "proposed " + std::to_string(proposed);
  } else {
    // None proposed: add one by the two-pick flow in the graph view, first and last scan
    // (they overlap: 12.9 m apart with 49 m range), else the two farthest apart that are visible.
    d.app->state().view = View::Graph;
    d.app->state().request_frame = true;
    d.frames(3);
    ASSERT_TRUE(d.click("loops/add"));
    ASSERT_TRUE(d.app->state().adding_loop);
    const auto picks = vertexPixels(d.app->renderer());
    ASSERT_GE(picks.size(), 2u) << "graph view: fewer than two scan vertices can be picked";
    session::ScanId a = picks.count(first) ? first : picks.begin()->first;
    session::ScanId b = picks.count(last) ? last : picks.rbegin()->first;
    std::printf("[balm workflow] no loop proposed: adding %lld -> %lld by two picks\n", static_cast<long long>(a),
                static_cast<long long>(b));
    d.clickAt(picks.at(a));
    d.clickAt(picks.at(b));
    ASSERT_EQ(s.loop_closures.size(), loops_before + 1) << "Add loop by two picks made no loop:\n" << d.logTail();
    loop_id = s.loop_closures.back().id;
    EXPECT_EQ(s.loop_closures.back().origin, session::LoopOrigin::Manual);
    d.app->state().view = View::Map;
    d.app->state().request_frame = true;
  }
  // Select it in the table, accept, Align.
  {
    d.app->state().loop_filter = 0;
    const std::string row = "loops/row/" + std::to_string(loop_id);
    d.frames(1);
    ASSERT_TRUE(d.click(row)) << "loop " << loop_id << " has no row in the table";
    ASSERT_TRUE(d.app->state().selected_loop && *d.app->state().selected_loop == loop_id);
    ASSERT_TRUE(d.click("loops/accept"));
    ASSERT_EQ(s.findLoop(loop_id)->status, LoopStatus::Accepted);
    const session::Pose3 before = s.findLoop(loop_id)->measurement;
    const std::size_t undo_before = d.app->stack().size();
    StepRow align;
    align.step = "align";
    const auto t0 = Clock::now();
    ASSERT_TRUE(d.click("loops/align"));
    const std::string label = "align loop " + std::to_string(loop_id);
    bool ended = false;
    while (!ended) {
      ASSERT_LT(secondsSince(t0), 120.0) << "Align of loop " << loop_id << " did not end:\n" << d.logTail();
      const double ms = d.frame();
      ++align.frames;
      align.max_frame_ms = std::max(align.max_frame_ms, ms);
      ended = d.app->stack().size() > undo_before;
      for (const auto& line : d.app->state().log) {
        // Align is a job like the steps: "align done in ...", "align failed: ...", "align was
        // cancelled" or "the session changed while align ran".
        ended |= line.text.rfind("align", 0) == 0 || line.text.find("while align ran") != std::string::npos;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    d.frames(2);
    align.seconds = secondsSince(t0);
    d.rows.push_back(align);
    const std::string errors = d.newErrors();
    EXPECT_EQ(errors, "") << "GUI step 'align' logged errors:\n" << errors;
    EXPECT_EQ(d.app->stack().undoLabel(), label) << d.logTail();
    const session::Pose3 after = s.findLoop(loop_id)->measurement;
    std::printf("[balm workflow] align moved loop %lld by %.3f m:\n%s", static_cast<long long>(loop_id),
                (after.translation() - before.translation()).norm(), d.logTail(2).c_str());
    EXPECT_EQ(s.findLoop(loop_id)->status, LoopStatus::Accepted);
  }

  // Pose graph: optimized poses for every scan.
  d.runStep("posegraph", 60);
  for (const auto& scan : s.scans) ASSERT_TRUE(scan.optimized) << "posegraph: scan " << scan.id << " has no optimized pose";

  // Refine, lighter than the default (the operator's Apply parameters).
  d.applyParameters("refine", {{"max_iterations", 8}});
  d.runStep("refine", 150);
  for (const auto& scan : s.scans) ASSERT_TRUE(scan.refined) << "refine: scan " << scan.id << " has no refined pose";

  // Flatten: a grid map.
  d.runStep("flatten", 120);
  ASSERT_FALSE(s.grid_map.empty()) << "flatten set no grid_map:\n" << d.logTail();
  ASSERT_TRUE(s.grid_data) << "the flatten result is the session's grid (written by the save)";

  // One obstacle stroke in the grid view from the top: a closed 2.4 m square around the middle
  // scan's position, where the robot drove (free space the coverage plan sweeps over).
  d.app->state().view = View::Grid;
  d.app->state().request_top_view = true;
  d.app->state().request_frame = true;
  d.frames(3);
  ASSERT_TRUE(d.app->mapEditor().grid()) << "the flattened grid was not opened for editing";
  ASSERT_TRUE(d.click("editor/tool/obstacle"));
  ASSERT_EQ(d.app->state().editor.tool, GridTool::Obstacle);
  d.app->state().editor.brush_radius = 0.3f;
  const Eigen::Vector2d centre = s.scans[s.scans.size() / 2].bestPose()->translation().head<2>();
  const auto cells_before = d.app->mapEditor().grid()->grid.cells;
  const std::size_t undo_before_stroke = d.app->stack().size();
  {
    StepRow paint;
    paint.step = "paint";
    const auto t_paint = Clock::now();
    const double h = 1.2;
    std::vector<Eigen::Vector2d> square;
    const Eigen::Vector2d corners[] = {{-h, -h}, {h, -h}, {h, h}, {-h, h}, {-h, -h}};
    for (int k = 0; k + 1 < 5; ++k) {
      for (int j = 0; j < 4; ++j) square.push_back(centre + corners[k] + (corners[k + 1] - corners[k]) * (j / 4.0));
    }
    square.push_back(centre + corners[4]);
    paint.frames = d.stroke(square, &paint.max_frame_ms);
    paint.seconds = secondsSince(t_paint);
    d.rows.push_back(paint);
  }
  EXPECT_EQ(d.app->stack().size(), undo_before_stroke + 1) << "a stroke is one undo entry";
  EXPECT_EQ(d.app->stack().undoLabel().rfind("brush obstacle", 0), 0u) << d.app->stack().undoLabel();
  std::vector<std::size_t> painted;  // cells the stroke made occupied
  {
    const auto& cells = d.app->mapEditor().grid()->grid.cells;
    for (std::size_t i = 0; i < cells.size(); ++i) {
      if (cells[i] != cells_before[i] && cells[i] == geometry::Occupancy::Occupied) painted.push_back(i);
    }
  }
  EXPECT_GT(painted.size(), 300u) << "the stroke painted too few cells";
  d.app->state().editor.tool = GridTool::Navigate;
  EXPECT_EQ(d.newErrors(), "");

  // Plan, with a short search budget, right after the stroke (as the operator works).
  d.applyParameters("plan", {{"time_limit", 5}});
  d.runStep("plan", 120);
  ASSERT_FALSE(s.plan.empty()) << "plan set no plan:\n" << d.logTail();
  ASSERT_TRUE(s.plan_data) << "the plan is the session's (written by the save)";
  // The plan must not drive through the obstacle just painted: its segments sampled every 2 cm,
  // the samples on painted cells counted.
  auto samplesOnTheStroke = [&](Eigen::Vector2d* first_hit) {
    const auto& g = d.app->mapEditor().grid()->grid;
    std::vector<char> is_painted(g.cells.size(), 0);
    for (const std::size_t i : painted) is_painted[i] = 1;
    const std::vector<Eigen::Vector3d> plan = parsePlanCsv(session::planOf(s)->csv, s.resolve(s.plan));
    std::size_t on_obstacle = 0;
    for (std::size_t k = 0; k + 1 < plan.size(); ++k) {
      const Eigen::Vector2d a = plan[k].head<2>(), b = plan[k + 1].head<2>();
      const int n = std::max(1, static_cast<int>((b - a).norm() / 0.02));
      for (int j = 0; j <= n; ++j) {
        const Eigen::Vector2d p = a + (b - a) * (static_cast<double>(j) / n);
        const Eigen::Vector2i c = mapping::cellOf(g, p);
        if (c.x() < 0 || c.y() < 0 || c.x() >= g.width || c.y() >= g.height) continue;
        if (is_painted[static_cast<std::size_t>(c.y()) * g.width + c.x()] && on_obstacle++ == 0) *first_hit = p;
      }
    }
    return on_obstacle;
  };
  Eigen::Vector2d first_hit(0, 0);
  const std::size_t on_obstacle = samplesOnTheStroke(&first_hit);
  std::printf("[balm workflow] plan samples (2 cm) on the obstacle painted before it ran: %zu\n", on_obstacle);
  // (The plan step plans on the session's grid, the stroke painted just before included.)
  EXPECT_EQ(on_obstacle, 0u) << "the plan drives through the obstacle painted just before Run plan (first at "
                             << first_hit.transpose() << " m, " << on_obstacle << " samples of 2 cm)";

  // Save.
  d.key(GLFW_KEY_S, /*ctrl=*/true);
  d.frames(2);
  EXPECT_TRUE(fs::exists(s.resolve(s.grid_map)));
  EXPECT_TRUE(fs::exists(s.resolve(s.plan)));
  EXPECT_TRUE(d.app->stack().isClean()) << d.logTail();
  EXPECT_FALSE(d.app->hasUnsavedChanges());
  EXPECT_EQ(d.newErrors(), "");

  // The final state in the map view, and its capture.
  d.app->state().view = View::Plan;
  d.app->state().request_top_view = true;
  d.app->state().request_frame = true;
  d.frames(4);
  if (const char* shot = std::getenv("MAPSTATION_BALM_SCREENSHOT")) {
    d.captureWindow(shot);
    EXPECT_TRUE(fs::exists(shot)) << d.logTail();
  }

  // 3. The saved folder has it all, read back from disk and reopened in the GUI.
  const session::Session saved = session::loadSession(dir);
  ASSERT_EQ(saved.scans.size(), 30u);
  for (const auto& scan : saved.scans) {
    EXPECT_TRUE(scan.initial && scan.odometry && scan.optimized && scan.refined) << "scan " << scan.id;
  }
  ASSERT_NE(saved.findLoop(loop_id), nullptr);
  EXPECT_EQ(saved.findLoop(loop_id)->status, LoopStatus::Accepted);
  EXPECT_TRUE(saved.findLoop(loop_id)->measurement.isApprox(s.findLoop(loop_id)->measurement, 1e-9));
  EXPECT_EQ(saved.grid_map, s.grid_map);
  EXPECT_EQ(saved.plan, s.plan);
  EXPECT_TRUE(saved.settings.contains("refine") && saved.settings["refine"]["max_iterations"] == 8);
  {
    const geometry::OccupancyGrid grid = io::readGridMap(saved.resolve(saved.grid_map));
    std::size_t kept = 0;
    for (const std::size_t i : painted) kept += grid.cells[i] == geometry::Occupancy::Occupied;
    EXPECT_EQ(kept, painted.size()) << "the painted stroke was not saved";
  }
  ASSERT_TRUE(d.app->openSession(dir)) << d.logTail();
  d.frames(3);
  EXPECT_EQ(d.app->session().loop_closures.size(), saved.loop_closures.size());
  EXPECT_FALSE(d.app->session().plan.empty());
  EXPECT_EQ(d.newErrors(), "");

  d.printTable();
  std::printf("total %.1f s\n", secondsSince(t_all));
}

}  // namespace
}  // namespace mapstation::gui
