// Controls that do what they say (issue #18), each driven through the GUI test driver: quick key
// taps, Top view in the map view, Frame all into the free part of the window, the wheel zooming
// about the cursor, controls that wait for a running job, Apply with unchanged parameters, the
// idle window waiting for events, the Help, log and loop-table layouts.
#include <gtest/gtest.h>
#include <imgui.h>
#include <imgui_internal.h>  // the Log window's horizontal scroll range

#include <chrono>
#include <cmath>
#include <thread>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include "gui_test_driver.hpp"
#include "gui_test_session.hpp"
#include "mapstation/gui/map_editor.hpp"  // worldToPixels
#include "mapstation/gui/panels.hpp"      // shortcuts()
#include "mapstation/gui/step_panels.hpp"  // PlanMotion
#include "mapstation/io/grid_map_io.hpp"  // the typed-values test's grid
#include "test_data.hpp"

namespace mapstation::gui {
namespace {

using Driver = test::GuiTestDriver;
using session::LoopStatus;

// A job of ~0.6 s that moves every pose 1 m up (the job the controls must not spoil).
pipeline::StepRegistry slowRegistry() { return test::withSlowOdometry(pipeline::StepRegistry::standard()); }

// Pixels of the 3D picture (not the panels over it) that differ from its background, inside and
// outside the rectangle [x0, x1) x [y0, y1).
std::pair<std::size_t, std::size_t> drawnPixels(const Renderer& r, int x0, int y0, int x1, int y1) {
  const auto image = r.readColor();
  const std::size_t corner = (static_cast<std::size_t>(r.height() - 1) * r.width() + (r.width() - 1)) * 4;
  std::size_t inside = 0, outside = 0;
  for (int y = 0; y < r.height(); ++y) {
    for (int x = 0; x < r.width(); ++x) {
      const std::size_t i = (static_cast<std::size_t>(y) * r.width() + x) * 4;
      const bool drawn = !std::equal(image.begin() + i, image.begin() + i + 3, image.begin() + corner);
      if (!drawn) continue;
      (x >= x0 && x < x1 && y >= y0 && y < y1 ? inside : outside) += 1;
    }
  }
  return {inside, outside};
}

TEST(GuiControls, QuickKeyTapsAreNotLost) {
  const auto dir = test::freshTempDir("gui_taps");
  test::makeGuiTestSession(dir, 4, 2);
  Driver d;
  ASSERT_TRUE(d.app->openSession(dir));
  d.waitForClouds();
  // Each tap goes down and up between two frames: the key is never down when a frame looks.
  d.tap(GLFW_KEY_3);
  EXPECT_EQ(d.app->state().view, View::Loops);
  d.tap(GLFW_KEY_4);
  EXPECT_EQ(d.app->state().view, View::Grid);
  d.tap(GLFW_KEY_1);
  EXPECT_EQ(d.app->state().view, View::Map);
  EXPECT_FALSE(d.app->state().show_help);
  d.tap(GLFW_KEY_F1);
  EXPECT_TRUE(d.app->state().show_help);
  d.tap(GLFW_KEY_T);
  EXPECT_TRUE(d.app->camera().orthographic);
  // Ctrl taps too: accept a loop, then a quick Ctrl+Z undoes it.
  d.click("loops/row/1");
  d.tap(GLFW_KEY_A);
  EXPECT_EQ(d.app->session().findLoop(1)->status, LoopStatus::Accepted);
  d.tap(GLFW_KEY_Z, /*ctrl=*/true);
  EXPECT_EQ(d.app->session().findLoop(1)->status, LoopStatus::Proposed);
}

TEST(GuiControls, TopViewWorksInTheMapView) {
  const auto dir = test::freshTempDir("gui_top_view");
  test::makeGuiTestSession(dir, 4, 1);
  Driver d(test::guiTestPipeline(), test::ClickScroll::IntoPanel);
  ASSERT_TRUE(d.app->openSession(dir));
  d.waitForClouds();
  ASSERT_EQ(d.app->state().view, View::Map);
  ASSERT_FALSE(d.app->camera().orthographic);
  d.key(GLFW_KEY_T);
  EXPECT_TRUE(d.app->camera().orthographic);
  EXPECT_GT(d.app->camera().pitch, 1.57f);
  EXPECT_EQ(d.app->state().view, View::Map);
  // Back to the map view's angle, then the button.
  d.key(GLFW_KEY_F);
  ASSERT_FALSE(d.app->camera().orthographic);
  d.click("header/view");
  ASSERT_TRUE(d.click("view/top"));
  d.frames(1);
  EXPECT_TRUE(d.app->camera().orthographic);
  EXPECT_GT(d.app->camera().pitch, 1.57f);
}

TEST(GuiControls, FrameAllFitsTheSceneBesideThePanelAndAboveTheLog) {
  const auto dir = test::freshTempDir("gui_frame_all");
  test::makeGuiTestSession(dir, 6, 2);
  Driver d;
  ASSERT_TRUE(d.app->openSession(dir));
  d.app->state().view = View::Graph;  // from the top: the fit is exact
  d.waitForClouds();
  d.key(GLFW_KEY_F);
  d.frames(1);
  const auto viewport = d.app->state().map_viewport;
  EXPECT_FLOAT_EQ(viewport[0], 400.f);
  EXPECT_FLOAT_EQ(viewport[3], Driver::kHeight - Driver::kLogHeight);
  const auto [inside, outside] = drawnPixels(d.app->renderer(), static_cast<int>(viewport[0]), static_cast<int>(viewport[1]),
                                             static_cast<int>(viewport[2]), static_cast<int>(viewport[3]));
  EXPECT_GT(inside, 500u);
  EXPECT_EQ(outside, 0u) << "pixels drawn under the panel or the log";
}

// The map view's perspective camera too: the box's corners fitted into the viewport (#18: the
// diagonal fit left 1968 pixels under the panel and 136 under the log).
TEST(GuiControls, FrameAllInTheMapViewFitsTheSceneBesideThePanelAndAboveTheLog) {
  const auto dir = test::freshTempDir("gui_frame_all_map");
  test::makeGuiTestSession(dir, 6, 2);
  Driver d;
  ASSERT_TRUE(d.app->openSession(dir));
  d.waitForClouds();
  ASSERT_EQ(d.app->state().view, View::Map);
  for (const bool button : {true, false}) {
    SCOPED_TRACE(button ? "the button" : "the key, after an orbit");
    if (button) {
      d.click("header/view");
      ASSERT_TRUE(d.click("view/frame"));  // the button, then the key
    } else {
      d.app->camera().orbit(300.f, -40.f);
      d.app->camera().distance *= 3.f;
      d.key(GLFW_KEY_F);
    }
    d.frames(2);
    ASSERT_FALSE(d.app->camera().orthographic);
    const auto viewport = d.app->state().map_viewport;
    ASSERT_FLOAT_EQ(viewport[0], 400.f);
    const auto [inside, outside] = drawnPixels(d.app->renderer(), static_cast<int>(viewport[0]), static_cast<int>(viewport[1]),
                                               static_cast<int>(viewport[2]), static_cast<int>(viewport[3]));
    EXPECT_GT(inside, 2000u);
    EXPECT_EQ(outside, 0u) << "pixels drawn under the panel or the log";
    // And the fit is close: the drawn pixels reach near two opposite edges of the viewport.
    const Renderer& r = d.app->renderer();
    const auto image = r.readColor();
    const std::size_t corner = (static_cast<std::size_t>(r.height() - 1) * r.width() + (r.width() - 1)) * 4;
    Eigen::Vector2f lo(1e9f, 1e9f), hi(-1e9f, -1e9f);
    for (int y = 0; y < r.height(); ++y) {
      for (int x = 0; x < r.width(); ++x) {
        const std::size_t i = (static_cast<std::size_t>(y) * r.width() + x) * 4;
        if (std::equal(image.begin() + i, image.begin() + i + 3, image.begin() + corner)) continue;
        lo = lo.cwiseMin(Eigen::Vector2f(x, y));
        hi = hi.cwiseMax(Eigen::Vector2f(x, y));
      }
    }
    const float slack_x = (viewport[2] - viewport[0]) - (hi.x() - lo.x()), slack_y = (viewport[3] - viewport[1]) - (hi.y() - lo.y());
    EXPECT_LT(std::min(slack_x, slack_y), 80.f) << "the scene fills the viewport in one direction";
  }
}

TEST(GuiControls, TheWheelZoomsAboutTheCursor) {
  const auto dir = test::freshTempDir("gui_zoom_cursor");
  test::makeGuiTestSession(dir, 6, 0);
  Driver d;
  ASSERT_TRUE(d.app->openSession(dir));
  d.app->state().view = View::Graph;
  d.app->state().request_frame = true;
  d.waitForClouds();
  // The scan drawn farthest from the window's centre, under the cursor.
  const Eigen::Vector2f centre(0.5f * Driver::kWidth, 0.5f * Driver::kHeight);
  Eigen::Vector3f world = Eigen::Vector3f::Zero();
  float farthest = -1.f;
  for (const auto& scan : d.app->session().scans) {
    const Eigen::Vector3f x = scan.bestPose()->translation().cast<float>();
    const Eigen::Vector2f p = worldToPixels(d.app->camera(), Driver::kWidth, Driver::kHeight, x);
    if ((p - centre).norm() > farthest) {
      farthest = (p - centre).norm();
      world = x;
    }
  }
  ASSERT_GT(farthest, 40.f);
  const Eigen::Vector2f before = worldToPixels(d.app->camera(), Driver::kWidth, Driver::kHeight, world);
  ASSERT_GT(before.x(), 400.f);
  const float distance = d.app->camera().distance;
  ImGuiIO& io = ImGui::GetIO();
  io.MousePos = ImVec2(before.x(), before.y());
  d.frame();
  io.MouseWheel = 2.f;
  d.frame();
  io.MouseWheel = 0.f;
  d.frame();
  EXPECT_LT(d.app->camera().distance, 0.8f * distance);
  const Eigen::Vector2f after = worldToPixels(d.app->camera(), Driver::kWidth, Driver::kHeight, world);
  EXPECT_LT((after - before).norm(), 1.0f) << "the point under the cursor moved from " << before.transpose() << " to "
                                           << after.transpose();
}

// The same in the map view's perspective camera, where the scan under the cursor lies off the
// target's plane: the eye moves along the ray through the cursor, so any depth stays put.
TEST(GuiControls, TheWheelZoomsAboutTheCursorInThePerspectiveMapView) {
  const auto dir = test::freshTempDir("gui_zoom_cursor_map");
  test::makeGuiTestSession(dir, 6, 0);
  Driver d;
  ASSERT_TRUE(d.app->openSession(dir));
  d.waitForClouds();
  ASSERT_EQ(d.app->state().view, View::Map);
  ASSERT_FALSE(d.app->camera().orthographic);
  // Each scan's position, and a point 3 m above the last one (off the target's plane).
  std::vector<Eigen::Vector3f> points;
  for (const auto& scan : d.app->session().scans) points.push_back(scan.bestPose()->translation().cast<float>());
  points.push_back(points.back() + Eigen::Vector3f(0.f, 0.f, 3.f));
  for (const Eigen::Vector3f& world : {points.front(), points.back()}) {
    const Eigen::Vector2f before = worldToPixels(d.app->camera(), Driver::kWidth, Driver::kHeight, world);
    ASSERT_GT(before.x(), 400.f);
    ASSERT_LT(before.y(), Driver::kHeight - Driver::kLogHeight);
    const float distance = d.app->camera().distance;
    const float depth_before = (d.app->camera().eye() - world).norm();
    ImGuiIO& io = ImGui::GetIO();
    io.MousePos = ImVec2(before.x(), before.y());
    d.frame();
    io.MouseWheel = 2.f;
    d.frame();
    io.MouseWheel = 0.f;
    d.frame();
    EXPECT_LT(d.app->camera().distance, 0.8f * distance);
    EXPECT_LT((d.app->camera().eye() - world).norm(), 0.9f * depth_before) << "the eye came closer to the point";
    const Eigen::Vector2f after = worldToPixels(d.app->camera(), Driver::kWidth, Driver::kHeight, world);
    EXPECT_LT((after - before).norm(), 2.0f) << "the point under the cursor moved from " << before.transpose() << " to "
                                             << after.transpose();
  }
}

TEST(GuiControls, ControlsThatWouldSpoilARunningJobWaitAndUnchangedParametersAreNoChange) {
  const auto dir = test::freshTempDir("gui_job_controls");
  test::makeGuiTestSession(dir, 3, 1);
  Driver d(test::guiTestPipeline(slowRegistry()));
  ASSERT_TRUE(d.app->openSession(dir));
  d.waitForClouds();
  // Apply with the parameters as shown: nothing changes, nothing to undo.
  d.click("loops/apply");
  EXPECT_FALSE(d.app->stack().canUndo());
  const auto apply_before = d.box("loops/apply");

  d.click("loops/row/1");
  ASSERT_EQ(d.app->jobs().start("odometry", d.app->session()), "");
  d.frames(2);
  // The panel keeps its layout when the job bar shows the job.
  EXPECT_FLOAT_EQ(d.box("loops/apply")[1], apply_before[1]);
  d.click("loops/accept");
  d.click("loops/apply");
  d.key(GLFW_KEY_A);
  d.key(GLFW_KEY_Z, /*ctrl=*/true);
  EXPECT_EQ(d.app->session().findLoop(1)->status, LoopStatus::Proposed);
  EXPECT_TRUE(d.app->jobs().running());
  d.waitForJob();
  // The job's result was applied: nothing spoilt it.
  EXPECT_NEAR(d.app->session().scans[0].odometry->translation().z(), 1.5, 1e-12);
  EXPECT_EQ(d.app->stack().undoLabel(), "odometry");
  // After it the controls work again.
  d.click("loops/accept");
  EXPECT_EQ(d.app->session().findLoop(1)->status, LoopStatus::Accepted);
}

TEST(GuiControls, AStaleResultIsRefused) {
  // The guard behind the disabled controls: an edit of something the step read (here its own
  // parameters) pushed while it ran makes its result stale; an edit of what it does not read
  // (a loop's status, another step's parameters: odometry reads neither) is kept beside it.
  const auto dir = test::freshTempDir("gui_stale");
  session::Session s = test::makeGuiTestSession(dir, 3, 1);
  session::CommandStack stack;
  JobRunner jobs(test::guiTestPipeline(slowRegistry()));
  ASSERT_EQ(jobs.start("odometry", s), "");
  stack.push(s, session::makeSetLoopStatusCommand(1, LoopStatus::Accepted));
  session::SessionPatch other;
  other.settings["refine"] = {{"max_iterations", 3}};
  stack.push(s, session::makePatchCommand("refine parameters", other));
  session::SessionPatch own;
  own.settings["odometry"] = {{"voxel_size", 0.5}};
  stack.push(s, session::makePatchCommand("odometry parameters", own));
  jobs.wait();
  auto finished = jobs.takeFinished();
  ASSERT_TRUE(finished.has_value());
  const std::string refused = applyFinishedStep(s, stack, *finished);
  EXPECT_NE(refused.find("its parameters changed while odometry ran"), std::string::npos) << refused;
  EXPECT_NEAR(s.scans[0].odometry->translation().z(), 0.5, 1e-12);
  EXPECT_EQ(stack.undoLabel(), "odometry parameters") << "only the edits are on the stack";

  // Without the change of its own parameters the result is applied over the other edits.
  stack.undo(s);
  ASSERT_EQ(jobs.start("odometry", s), "");
  stack.push(s, session::makeSetLoopStatusCommand(1, LoopStatus::Rejected));
  jobs.wait();
  finished = jobs.takeFinished();
  ASSERT_TRUE(finished.has_value());
  EXPECT_EQ(applyFinishedStep(s, stack, *finished), "");
  EXPECT_NEAR(s.scans[0].odometry->translation().z(), 1.5, 1e-12);
  EXPECT_EQ(s.findLoop(1)->status, LoopStatus::Rejected);
  EXPECT_EQ(stack.undoLabel(), "odometry");
}

TEST(GuiControls, TheIdleWindowWaitsForEvents) {
  const auto dir = test::freshTempDir("gui_idle");
  test::makeGuiTestSession(dir, 3, 1);
  Driver d(test::guiTestPipeline(slowRegistry()));
  ASSERT_TRUE(d.app->openSession(dir));
  d.waitForClouds();
  d.frames(8);
  EXPECT_TRUE(d.app->wantsToWait());
  d.app->onKey(GLFW_KEY_2, GLFW_PRESS, 0);
  EXPECT_FALSE(d.app->wantsToWait()) << "a key waits to be read";
  d.frame();
  EXPECT_FALSE(d.app->wantsToWait());
  d.frames(8);
  EXPECT_TRUE(d.app->wantsToWait());
  ASSERT_EQ(d.app->jobs().start("odometry", d.app->session()), "");
  d.frames(4);
  EXPECT_FALSE(d.app->wantsToWait()) << "a running job keeps the frames coming";
  d.waitForJob();
  d.frames(8);
  EXPECT_TRUE(d.app->wantsToWait());
}

TEST(GuiControls, HelpLogAndLoopTableFitTheirText) {
  const auto dir = test::freshTempDir("gui_layout");
  test::makeGuiTestSession(dir, 4, 1, [](session::Session& s) { s.loop_closures[0].origin = session::LoopOrigin::Manual; });
  Driver d;
  ASSERT_TRUE(d.app->openSession(dir));
  d.app->state().addLog(LogLevel::Info, "a long log line " + std::string(400, 'x') + " that runs past the window's edge");
  d.tap(GLFW_KEY_F1);
  d.frames(2);
  // Help: every row wraps inside the window at the default width.
  const auto window = d.box("help/window");
  for (std::size_t i = 0; i < shortcuts().size(); ++i) {
    const auto keys = d.box("help/keys/" + std::to_string(i)), action = d.box("help/action/" + std::to_string(i));
    EXPECT_LE(keys[2], action[0]) << shortcuts()[i].keys;
    EXPECT_LE(action[2], window[2]) << shortcuts()[i].action;
  }
  // Log: the long line scrolls sideways.
  ImGuiWindow* log = ImGui::FindWindowByName("Log");
  ASSERT_NE(log, nullptr);
  EXPECT_GT(log->ScrollMax.x, 100.f);
  // Loop table: "proposed (manual)" ends before the next column starts.
  const auto status = d.box("loops/status/1"), fitness = d.box("loops/fitness/1");
  EXPECT_LE(status[2], fitness[0]);
}

TEST(GuiControls, AScanListRowSelectsAndFramesItsScan) {
  const auto dir = test::freshTempDir("gui_scan_row");
  test::makeGuiTestSession(dir, 6, 1);
  Driver d(test::guiTestPipeline(), test::ClickScroll::IntoPanel);
  ASSERT_TRUE(d.app->openSession(dir));
  d.waitForClouds();
  d.click("loops/row/1");
  ASSERT_TRUE(d.app->state().selected_loop.has_value());
  ASSERT_TRUE(d.click("session/scans"));
  d.frames(1);
  const session::ScanId id = d.app->session().scans.back().id;
  ASSERT_TRUE(d.click("session/scan/" + std::to_string(id)));
  d.frames(1);
  ASSERT_TRUE(d.app->state().selected_scan.has_value());
  EXPECT_EQ(*d.app->state().selected_scan, id);
  EXPECT_FALSE(d.app->state().selected_loop.has_value()) << "the loop's colours would hide the scan";
  // Framed: the scan's position sits near the middle of the free part of the window.
  const Eigen::Vector3f at = d.app->session().scans.back().bestPose()->translation().cast<float>();
  const Eigen::Vector2f p = worldToPixels(d.app->camera(), Driver::kWidth, Driver::kHeight, at);
  const auto v = d.app->state().map_viewport;
  EXPECT_NEAR(p.x(), 0.5f * (v[0] + v[2]), 0.25f * (v[2] - v[0]));
  EXPECT_NEAR(p.y(), 0.5f * (v[1] + v[3]), 0.25f * (v[3] - v[1]));
}

TEST(GuiControls, TypedValuesStayInTheSliderRanges) {
  // A grid (the brush radius) and a plan (the animation's time and speed) beside the scans, a loop
  // for the workbench's nudge fields.
  const auto dir = test::freshTempDir("gui_typed_clamp");
  test::makeGuiTestSession(dir, 3, 1, [&dir](session::Session& s) {
    geometry::OccupancyGrid grid(100, 60, 0.1, geometry::Occupancy::Free);
    grid.origin_x = -2.0;
    grid.origin_y = -3.0;
    io::writeGridMap(dir / "grid.yaml", grid);
    s.grid_map = "grid.yaml";
    auto plan = std::make_shared<session::PlanData>();
    plan->csv = "x,y,t\n-1.0000,1.0000,0.000\n6.0000,1.0000,14.000\n6.0000,2.0000,17.000\n";
    s.plan = "plan.csv";
    s.plan_data = plan;
  });
  Driver d(test::guiTestPipeline(), test::ClickScroll::IntoPanel);
  ASSERT_TRUE(d.app->openSession(dir));
  d.waitForClouds();
  d.click("header/view");
  ImGuiIO& io = ImGui::GetIO();
  // Ctrl+click turns a slider into a text field; type far out of range, then Enter.
  auto type = [&](const std::string& widget, const std::string& text) {
    d.scrollTo(widget);
    io.MousePos = d.centre(widget);
    d.frame();
    io.KeyCtrl = true;
    io.MouseDown[0] = true;
    d.frame();
    io.MouseDown[0] = false;
    d.frame();
    io.KeyCtrl = false;
    for (const char ch : text) {
      io.AddInputCharacter(static_cast<unsigned>(ch));
      d.frame();
    }
    io.KeysDown[GLFW_KEY_ENTER] = true;
    d.frame();
    io.KeysDown[GLFW_KEY_ENTER] = false;
    d.frames(2);
  };
  type("view/point_size", "150000");
  EXPECT_GE(d.app->state().point_size, 1.0f);
  EXPECT_LE(d.app->state().point_size, 6.0f);
  EXPECT_GT(d.app->state().point_size, 5.0f) << "the typed value, clamped (" << d.app->state().point_size << ")";
  type("view/point_budget", "999999999");
  EXPECT_EQ(d.app->state().point_budget, 20000000);
  // The grid editor's brush radius (0 to 3 m).
  ASSERT_TRUE(d.openSection("flatten"));
  type("editor/radius", "150000");
  EXPECT_FLOAT_EQ(d.app->state().editor.brush_radius, 3.0f);
  type("editor/radius", "-7");
  EXPECT_FLOAT_EQ(d.app->state().editor.brush_radius, 0.0f);
  // The plan animation's speed (0.1 to 100 x) and time (0 to the plan's time).
  ASSERT_TRUE(d.openSection("plan"));
  ASSERT_TRUE(d.app->state().plan_motion);
  type("plan/speed", "1000000");
  EXPECT_FLOAT_EQ(d.app->state().plan_speed, 100.0f);
  type("plan/speed", "0");
  EXPECT_FLOAT_EQ(d.app->state().plan_speed, 0.1f);
  type("plan/time", "1e9");
  EXPECT_NEAR(d.app->state().plan_time, d.app->state().plan_motion->total_time, 1e-3);
  type("plan/time", "-50");
  EXPECT_EQ(d.app->state().plan_time, 0.0);
  // The autosave interval (0: at once, to an hour), a text field.
  test::typeInto(d, "session/autosave", "99999999", /*enter=*/true);
  EXPECT_FLOAT_EQ(d.app->state().autosave_seconds, 3600.f);
  test::typeInto(d, "session/autosave", "-5", /*enter=*/true);
  EXPECT_FLOAT_EQ(d.app->state().autosave_seconds, 0.f);
  // The workbench's nudge fields (+-20 m, +-180 degrees).
  d.click("loops/row/1");
  ASSERT_TRUE(d.click("workbench/open"));
  d.frames(2);
  test::typeInto(d, "workbench/nudge_x", "1000", /*enter=*/true);
  EXPECT_FLOAT_EQ(d.app->state().workbench.nudge[0], 20.f);
  test::typeInto(d, "workbench/nudge_w", "-9999", /*enter=*/true);
  EXPECT_FLOAT_EQ(d.app->state().workbench.nudge[3], -180.f);
}

TEST(GuiControls, AddLoopPicksOnAnEdgeChooseItsNearerScan) {
  const auto dir = test::freshTempDir("gui_edge_pick");
  test::makeGuiTestSession(dir, 4, 0);
  Driver d;
  ASSERT_TRUE(d.app->openSession(dir));
  d.app->state().view = View::Graph;  // edges drawn over the trajectory
  d.app->state().request_frame = true;
  d.waitForClouds();
  d.click("loops/add");
  ASSERT_TRUE(d.app->state().adding_loop);
  // A pixel of an odometry edge, away from its vertices, right of the panel.
  const Renderer& r = d.app->renderer();
  std::optional<std::pair<Pick, ImVec2>> edge;
  for (int y = 0; y < r.height() - 160 && !edge; y += 2) {
    for (int x = 420; x < r.width() && !edge; x += 2) {
      const Pick p = r.pick(x, y);
      if (p.kind == PickKind::Edge && r.pickNear(x, y, 5).kind == PickKind::Edge) {
        edge = {{p, ImVec2(static_cast<float>(x), static_cast<float>(y))}};
      }
    }
  }
  ASSERT_TRUE(edge.has_value()) << "no edge pixel found";
  const auto& e = d.app->session().edges[static_cast<std::size_t>(edge->first.id)];
  d.clickAt(edge->second);
  ASSERT_EQ(d.app->state().add_loop_picks.size(), 1u) << "the click on the edge did not count";
  const session::ScanId picked = d.app->state().add_loop_picks.front();
  EXPECT_TRUE(picked == e.from || picked == e.to);
  // The nearer end on the screen.
  auto pixelsTo = [&](session::ScanId id) {
    const Eigen::Vector3f at = d.app->session().findScan(id)->bestPose()->translation().cast<float>();
    const Eigen::Vector2f p = worldToPixels(d.app->camera(), Driver::kWidth, Driver::kHeight, at);
    return (p - Eigen::Vector2f(edge->second.x, edge->second.y)).norm();
  };
  EXPECT_LE(pixelsTo(picked), pixelsTo(picked == e.from ? e.to : e.from));
  d.frames(1);
  EXPECT_TRUE(d.has("loops/picked")) << "the panel names the scan picked first";
}

}  // namespace
}  // namespace mapstation::gui
