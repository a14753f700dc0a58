// The pick display and the loop workbench (#18), driven through the GUI test driver: what the
// operator sees (pixels of the 3D view, the points drawn, the panel's widgets) and what the
// session holds after Align / Accept.
#include <gtest/gtest.h>
#include <imgui.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <thread>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include "gui_test_driver.hpp"
#include "gui_test_session.hpp"
#include "loop_workbench_test_support.hpp"
#include "mapstation/gui/loop_workbench_gizmo.hpp"
#include "mapstation/gui/loop_workbench_pick.hpp"
#include "mapstation/gui/pick_id.hpp"
#include "test_data.hpp"

namespace mapstation::gui {
namespace {

using Driver = test::GuiTestDriver;
using session::LoopStatus;

using namespace workbench_test;

// Window pixel of a world point in the last frame's camera (nullopt: behind or outside).
std::optional<std::pair<int, int>> project(Driver& d, const Eigen::Vector3f& p) {
  const Renderer& r = d.app->renderer();
  const Eigen::Vector4f clip = d.app->camera().viewProjection(r.width(), r.height()) * p.homogeneous();
  if (clip.w() <= 0.f) return std::nullopt;
  const int x = static_cast<int>((clip.x() / clip.w() + 1.f) * 0.5f * static_cast<float>(r.width()));
  const int y = static_cast<int>((1.f - clip.y() / clip.w()) * 0.5f * static_cast<float>(r.height()));
  if (x < 0 || y < 0 || x >= r.width() || y >= r.height()) return std::nullopt;
  return std::make_pair(x, y);
}

// The share of a scan's display points whose pixel shows `color` (the points it draws whole).
double shareOfPointsIn(Driver& d, session::ScanId id, const session::Pose3& pose, const Rgba& color) {
  const auto points = d.app->clouds().get(id);
  const auto image = d.app->renderer().readColor();
  std::size_t seen = 0, coloured = 0;
  const Eigen::Isometry3f T = pose.cast<float>();
  for (const auto& p : *points) {
    const auto px = project(d, T * p.head<3>());
    if (!px || px->first < 420 || px->second > d.app->renderer().height() - 160) continue;  // under the panels
    ++seen;
    coloured += pixelAt(image, d.app->renderer().width(), px->first, px->second) == color;
  }
  return seen == 0 ? 0.0 : static_cast<double>(coloured) / static_cast<double>(seen);
}

// A pixel right of the panel whose pick is one of the scan `id`'s points.
std::optional<ImVec2> pixelPicking(Driver& d, session::ScanId id) {
  const Renderer& r = d.app->renderer();
  for (int y = 20; y < r.height() - 160; y += 2) {
    for (int x = 420; x < r.width(); x += 2) {
      const Pick p = r.pick(x, y);
      if (p.kind == PickKind::Scan && p.id == id && d.app->renderer().pickNear(x, y, 5) == p) {
        return ImVec2(static_cast<float>(x), static_cast<float>(y));
      }
    }
  }
  return std::nullopt;
}

TEST(LoopWorkbench, PickedScanIsDrawnWholeOnTopWithTheMapDimmed) {
  const auto dir = test::freshTempDir("wb_pick_display");
  test::makeGuiTestSession(dir, 4, 0);
  Driver d(test::guiTestPipeline(), test::ClickScroll::IntoPanel);
  ASSERT_TRUE(d.app->openSession(dir));
  d.waitForClouds();
  d.app->state().point_budget = 1000;  // far below the map: every scan is thinned
  d.frames(3);
  const std::size_t scan_points = d.app->clouds().get(1)->size();
  ASSERT_GT(scan_points, 1500u);
  EXPECT_LE(d.app->lastFrame().points_drawn, 1010u);
  auto image = d.app->renderer().readColor();
  EXPECT_EQ(countColor(image, palette::kSelectionFrom), 0u);
  EXPECT_EQ(countColor(image, palette::kDimmedPoints), 0u) << "the map view colours by height";

  d.click("loops/add");
  ASSERT_TRUE(d.app->state().adding_loop);
  const auto at = pixelPicking(d, 1);
  ASSERT_TRUE(at);
  d.clickAt(*at);
  ASSERT_EQ(d.app->state().add_loop_picks, std::vector<session::ScanId>{1});
  d.frames(2);
  // The picked scan: every point drawn whatever the budget, in magenta, over the rest.
  EXPECT_EQ(d.app->lastFrame().points_on_top, scan_points);
  EXPECT_GE(d.app->lastFrame().points_drawn, scan_points);
  EXPECT_LE(d.app->lastFrame().points_drawn - scan_points, 1010u) << "the rest keeps the budget";
  const auto pose = *d.app->session().findScan(1)->bestPose();
  EXPECT_GT(shareOfPointsIn(d, 1, pose, palette::kSelectionFrom), 0.9);
  image = d.app->renderer().readColor();
  EXPECT_GT(countColor(image, palette::kSelectionFrom), 500u);
  EXPECT_GT(countColor(image, palette::kDimmedPoints), 50u) << "the rest of the map is dimmed";
  // Its number is in the panel.
  EXPECT_TRUE(d.has("loops/picked"));

  // The second pick finishes the loop; with a selected scan beside it, the two in contrast.
  d.click("loops/cancel_add");
  EXPECT_FALSE(d.app->state().adding_loop);
  const auto at2 = pixelPicking(d, 2);
  ASSERT_TRUE(at2);
  d.clickAt(*at2);
  ASSERT_EQ(d.app->state().selected_scan, std::optional<session::ScanId>(2));
  d.frames(1);
  EXPECT_TRUE(d.has("loops/selected_scan"));
  d.frames(2);
  EXPECT_EQ(d.app->lastFrame().points_on_top, d.app->clouds().get(2)->size());
  d.click("loops/add");
  const auto at1 = pixelPicking(d, 1);
  ASSERT_TRUE(at1);
  d.clickAt(*at1);
  d.frames(2);
  EXPECT_EQ(d.app->lastFrame().points_on_top, scan_points + d.app->clouds().get(2)->size());
  image = d.app->renderer().readColor();
  EXPECT_GT(countColor(image, palette::kSelectionFrom), 200u);  // the pick
  EXPECT_GT(countColor(image, palette::kSelectionTo), 200u);    // the selected scan
}

TEST(LoopWorkbench, APickOnTheTrajectoryChoosesTheNearestScan) {
  const auto dir = test::freshTempDir("wb_trajectory_pick");
  test::makeGuiTestSession(dir, 4, 0);
  Driver d;
  ASSERT_TRUE(d.app->openSession(dir));
  d.waitForClouds();
  const auto& s = d.app->session();
  const Renderer& r = d.app->renderer();
  // A line strip's segment carries one end's id: every trajectory pixel is checked against the
  // scan nearest on the screen.
  int checked = 0, disagreed_before = 0;
  for (int y = 20; y < r.height() - 160 && checked < 400; y += 3) {
    for (int x = 420; x < r.width() && checked < 400; x += 3) {
      const Pick p = r.pick(x, y);
      if (p.kind != PickKind::Vertex) continue;
      session::ScanId nearest = -1;
      float best = 1e30f;
      for (const auto& scan : s.scans) {
        const auto px = project(d, scan.bestPose()->translation().cast<float>());
        if (!px) continue;
        const float d2 = static_cast<float>((px->first - x) * (px->first - x) + (px->second - y) * (px->second - y));
        if (d2 < best) best = d2, nearest = scan.id;
      }
      disagreed_before += p.id != nearest;
      EXPECT_EQ(nearestScanOnTrajectory(s, d.app->camera(), r.width(), r.height(), p, static_cast<float>(x),
                                        static_cast<float>(y)).id, nearest) << "at " << x << "," << y;
      ++checked;
    }
  }
  ASSERT_GT(checked, 5);
  EXPECT_GT(disagreed_before, 0) << "the raw pick ids already were the nearest scans: the case is not exercised";
  // Through the GUI: a click on a trajectory pixel whose raw id is the farther end selects the nearer.
  for (int y = 20; y < r.height() - 160; y += 3) {
    for (int x = 420; x < r.width(); x += 3) {
      const Pick p = r.pick(x, y);
      if (p.kind != PickKind::Vertex || !(r.pickNear(x, y, 5) == p)) continue;
      const Pick nearest = nearestScanOnTrajectory(s, d.app->camera(), r.width(), r.height(), p, static_cast<float>(x),
                                                   static_cast<float>(y));
      if (nearest.id == p.id) continue;
      d.clickAt(ImVec2(static_cast<float>(x), static_cast<float>(y)));
      EXPECT_EQ(d.app->state().selected_scan, std::optional<session::ScanId>(nearest.id));
      return;
    }
  }
  ADD_FAILURE() << "no trajectory pixel whose raw id is the farther scan";
}

TEST(LoopWorkbench, TheWorkbenchShowsThePairAloneAndLeavingRestoresTheView) {
  const auto dir = test::freshTempDir("wb_alone");
  test::makeGuiTestSession(dir, 4, 1);
  Driver d(test::guiTestPipeline(), test::ClickScroll::IntoPanel);
  ASSERT_TRUE(d.app->openSession(dir));
  d.waitForClouds();
  d.click("loops/row/1");
  d.frames(2);
  const session::LoopClosure loop = *d.app->session().findLoop(1);
  auto image = d.app->renderer().readColor();
  ASSERT_GT(countColor(image, palette::kDimmedPoints), 50u) << "the other scans, dimmed";
  const OrbitCamera before = d.app->camera();

  ASSERT_TRUE(d.click("workbench/open"));
  d.frames(3);
  ASSERT_EQ(d.app->state().workbench.loop, std::optional<session::LoopId>(1));
  image = d.app->renderer().readColor();
  EXPECT_EQ(countColor(image, palette::kDimmedPoints), 0u) << "the map is hidden";
  EXPECT_GT(countColor(image, palette::kSelectionFrom), 100u);
  EXPECT_GT(countColor(image, palette::kSelectionTo), 100u);
  const std::size_t pair = d.app->clouds().get(loop.from)->size() + d.app->clouds().get(loop.to)->size();
  EXPECT_EQ(d.app->lastFrame().points_drawn, pair) << "the two scans whole, nothing else";
  EXPECT_TRUE(d.has("workbench/figures"));

  ASSERT_TRUE(d.click("workbench/leave"));
  d.frames(3);
  EXPECT_FALSE(d.app->state().workbench.loop);
  const OrbitCamera& after = d.app->camera();
  EXPECT_TRUE(after.target.isApprox(before.target));
  EXPECT_FLOAT_EQ(after.yaw, before.yaw);
  EXPECT_FLOAT_EQ(after.distance, before.distance);
  image = d.app->renderer().readColor();
  EXPECT_GT(countColor(image, palette::kDimmedPoints), 50u) << "the map view is back";
  EXPECT_TRUE(d.app->stack().isClean()) << "opening and leaving changes nothing";
}

// Clicks the "+" step button of a nudge field `times` times.
void stepUp(Driver& d, const std::string& field, int times) {
  d.scrollTo(field);
  const auto b = d.box(field);
  const ImVec2 plus(b[2] - 0.5f * (b[3] - b[1]), 0.5f * (b[1] + b[3]));
  for (int i = 0; i < times; ++i) d.clickAt(plus);
}

TEST(LoopWorkbench, ANudgeMovesTheAlignStartAndTheFiguresShowBeforeAccept) {
  const auto dir = test::freshTempDir("wb_nudge_align");
  const session::Pose3 guess = offGuess();
  test::makeGuiTestSession(dir, 3, 1, [&guess](session::Session& s) { s.loop_closures[0].measurement = guess; });
  Driver d(test::guiTestPipeline(), test::ClickScroll::IntoPanel);
  ASSERT_TRUE(d.app->openSession(dir));
  d.waitForClouds();
  d.click("loops/row/1");
  ASSERT_TRUE(d.click("workbench/open"));
  d.frames(3);
  const auto image_start = d.app->renderer().readColor();

  // Two steps of +5 cm in x and one of +1 degree in yaw: the source moves on the screen at once,
  // the session not yet.
  stepUp(d, "workbench/nudge_x", 2);
  stepUp(d, "workbench/nudge_w", 1);
  const auto& nudge = d.app->state().workbench.nudge;
  EXPECT_NEAR(nudge[0], 0.10f, 1e-5f);
  EXPECT_NEAR(nudge[3], 1.0f, 1e-5f);
  d.frames(2);
  const auto image_nudged = d.app->renderer().readColor();
  EXPECT_NE(image_start, image_nudged) << "the nudged source is drawn where it now is";
  EXPECT_TRUE(d.app->session().findLoop(1)->measurement.isApprox(guess)) << "only Align or Accept applies it";
  EXPECT_FALSE(d.app->state().workbench.figures.is_object());

  ASSERT_TRUE(d.click("workbench/align"));
  waitForAlign(d);
  const auto& wb = d.app->state().workbench;
  ASSERT_TRUE(wb.align_start.has_value()) << wb.align_message;
  const session::Pose3 expected_start = nudgedMeasurement(guess, {0.1f, 0.f, 0.f, 1.f}, wb.pivot);
  const Eigen::Matrix4d start = Eigen::Map<const Eigen::Matrix4d>(wb.align_start->data());
  EXPECT_TRUE(start.isApprox(expected_start.matrix(), 1e-6)) << "Align started from the nudged guess";
  EXPECT_FALSE(start.isApprox(guess.matrix(), 1e-3));
  // The figures the registration gave, shown in the panel.
  ASSERT_TRUE(wb.figures.is_object()) << wb.align_message;
  EXPECT_TRUE(wb.figures.value("usable", false));
  EXPECT_GT(wb.figures.value("fitness", 0.0), 0.5);
  EXPECT_LT(wb.figures.value("inlier_rmse", 1.0), 0.05);
  ASSERT_TRUE(wb.figures.contains("information_diagonal"));
  ASSERT_EQ(wb.figures["information_diagonal"].size(), 6u);
  for (const auto& v : wb.figures["information_diagonal"]) EXPECT_GT(v.get<double>(), 0.0) << "an information matrix's diagonal";
  EXPECT_TRUE(d.has("workbench/figures"));
  const auto& m = d.app->session().findLoop(1)->measurement;
  EXPECT_LT(m.translation().norm(), 0.01);
  EXPECT_EQ(d.app->stack().undoLabel(), "align loop 1");
  EXPECT_EQ(d.app->session().findLoop(1)->status, LoopStatus::Proposed) << "nothing decided before Accept";

  // Before / after the ICP: the source moves between the start and the result.
  d.frames(2);
  const auto image_after = d.app->renderer().readColor();
  ASSERT_TRUE(d.click("workbench/before"));
  d.frames(2);
  EXPECT_FALSE(d.app->state().workbench.show_after);
  const auto image_before = d.app->renderer().readColor();
  EXPECT_NE(image_after, image_before);
  ASSERT_TRUE(d.click("workbench/after"));
  EXPECT_TRUE(d.app->state().workbench.show_after);

  // Accept: the session's loop is the aligned one, accepted; the workbench closes.
  const session::Pose3 aligned = d.app->session().findLoop(1)->measurement;
  ASSERT_TRUE(d.click("workbench/accept"));
  d.frames(2);
  const auto& accepted = *d.app->session().findLoop(1);
  EXPECT_EQ(accepted.status, LoopStatus::Accepted);
  EXPECT_TRUE(accepted.measurement.isApprox(aligned));
  EXPECT_GT(accepted.fitness, 0.5);
  EXPECT_FALSE(d.app->state().workbench.loop);
  // Undo walks back: accept, align, the nudge (the measurement Align started from), the guess.
  d.key(GLFW_KEY_Z, true);
  EXPECT_EQ(d.app->session().findLoop(1)->status, LoopStatus::Proposed);
  d.key(GLFW_KEY_Z, true);
  EXPECT_TRUE(d.app->session().findLoop(1)->measurement.matrix().isApprox(expected_start.matrix(), 1e-9));
  EXPECT_EQ(d.app->stack().undoLabel(), "nudge loop 1");
  d.key(GLFW_KEY_Z, true);
  EXPECT_TRUE(d.app->session().findLoop(1)->measurement.isApprox(guess));
}

TEST(LoopWorkbench, UndoingTheAlignDropsItsFiguresAndEscLeaves) {
  const auto dir = test::freshTempDir("wb_undo_esc");
  const session::Pose3 guess = offGuess();
  test::makeGuiTestSession(dir, 3, 1, [&guess](session::Session& s) { s.loop_closures[0].measurement = guess; });
  Driver d(test::guiTestPipeline(), test::ClickScroll::IntoPanel);
  ASSERT_TRUE(d.app->openSession(dir));
  d.waitForClouds();
  d.click("loops/row/1");
  const OrbitCamera before = d.app->camera();
  ASSERT_TRUE(d.click("workbench/open"));
  d.frames(3);
  ASSERT_TRUE(d.click("workbench/align"));  // no nudge: from the loop's measurement, one undo
  waitForAlign(d);
  ASSERT_TRUE(d.app->state().workbench.figures.is_object());
  ASSERT_TRUE(d.app->state().workbench.align_result);
  const Eigen::Matrix4d start = Eigen::Map<const Eigen::Matrix4d>(d.app->state().workbench.align_start->data());
  EXPECT_TRUE(start.isApprox(guess.matrix(), 1e-12));
  EXPECT_EQ(d.app->stack().undoLabel(), "align loop 1");
  d.key(GLFW_KEY_Z, true);
  d.frames(1);
  EXPECT_TRUE(d.app->session().findLoop(1)->measurement.isApprox(guess));
  EXPECT_FALSE(d.app->state().workbench.align_result) << "the figures no longer describe the loop";
  EXPECT_FALSE(d.app->state().workbench.figures.is_object());
  EXPECT_TRUE(d.app->state().workbench.loop);
  d.key(GLFW_KEY_ESCAPE);
  d.frames(2);
  EXPECT_FALSE(d.app->state().workbench.loop);
  EXPECT_TRUE(d.app->camera().target.isApprox(before.target));
  EXPECT_FLOAT_EQ(d.app->camera().distance, before.distance);
}

TEST(LoopWorkbench, CtrlDragNudgesTheSourceAndAcceptAppliesIt) {
  const auto dir = test::freshTempDir("wb_drag");
  test::makeGuiTestSession(dir, 3, 1);
  Driver d(test::guiTestPipeline(), test::ClickScroll::IntoPanel);
  ASSERT_TRUE(d.app->openSession(dir));
  d.waitForClouds();
  d.click("loops/row/1");
  ASSERT_TRUE(d.click("workbench/open"));
  d.frames(3);
  const session::Pose3 measurement = d.app->session().findLoop(1)->measurement;
  const OrbitCamera camera = d.app->camera();
  ImGuiIO& io = ImGui::GetIO();
  io.KeyCtrl = true;
  io.MousePos = ImVec2(800, 400);
  d.frame();
  io.MouseDown[0] = true;
  d.frame();
  for (int i = 0; i < 10; ++i) {
    io.MousePos.x += 8.f;
    d.frame();
  }
  io.MouseDown[0] = false;
  d.frame();
  io.KeyCtrl = false;
  d.frames(2);
  const auto nudge = d.app->state().workbench.nudge;
  const double moved = Eigen::Vector3d(nudge[0], nudge[1], nudge[2]).norm();
  const double expected = 80.0 * camera.metresPerPixel(d.app->renderer().height());
  EXPECT_NEAR(moved, expected, 0.25 * expected) << "80 px of drag, at the view's scale";
  EXPECT_EQ(nudge[3], 0.f);
  EXPECT_TRUE(d.app->camera().target.isApprox(camera.target));
  EXPECT_FLOAT_EQ(d.app->camera().yaw, camera.yaw) << "the camera did not orbit";
  EXPECT_TRUE(d.app->session().findLoop(1)->measurement.isApprox(measurement));

  // Accept with the nudge pending: the nudge, then the status (two undos).
  const auto pivot = d.app->state().workbench.pivot;
  ASSERT_TRUE(d.click("workbench/accept"));
  d.frames(2);
  const auto& loop = *d.app->session().findLoop(1);
  EXPECT_EQ(loop.status, LoopStatus::Accepted);
  EXPECT_TRUE(loop.measurement.matrix().isApprox(nudgedMeasurement(measurement, nudge, pivot).matrix(), 1e-9));
  d.key(GLFW_KEY_Z, true);
  EXPECT_EQ(d.app->stack().undoLabel(), "nudge loop 1");
}

// screenshots/loop_workbench.png: the workbench on a copy of the demo garage session
// (MAPSTATION_WORKBENCH_DEMO=<copy>, MAPSTATION_WORKBENCH_SCREENSHOT=<png>): its accepted loop,
// nudged 10 cm along x by dragging the handle's x arrow, aligned, the result shown, the cursor
// on the x arrow (lit).
TEST(LoopWorkbench, DemoScreenshot) {
  const char* demo = std::getenv("MAPSTATION_WORKBENCH_DEMO");
  const char* png = std::getenv("MAPSTATION_WORKBENCH_SCREENSHOT");
  if (!demo || !png) GTEST_SKIP() << "set MAPSTATION_WORKBENCH_DEMO and MAPSTATION_WORKBENCH_SCREENSHOT";
  Driver d(test::guiTestPipeline(), test::ClickScroll::IntoPanel);
  ASSERT_TRUE(d.app->openSession(demo));
  for (int i = 0; i < 20000 && d.app->cloudLoader().running(); ++i) {
    d.app->frame();
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  d.frames(2);
  ASSERT_FALSE(d.app->session().loop_closures.empty());
  // The first accepted loop (the demo's real one), else the first.
  session::LoopId id = d.app->session().loop_closures.front().id;
  for (const auto& loop : d.app->session().loop_closures) {
    if (loop.status == LoopStatus::Accepted) {
      id = loop.id;
      break;
    }
  }
  ASSERT_TRUE(d.click("loops/row/" + std::to_string(id)));
  ASSERT_TRUE(d.click("workbench/open"));
  d.frames(3);
  ImGui::GetIO().MousePos = ImVec2(1270.f, 20.f);
  d.frames(2);
  dragArrow(d, 0, 0.1f / handleFrame(d).arrow_length);
  const float nudged = d.app->state().workbench.nudge[0];
  EXPECT_NEAR(nudged, 0.1f, 0.02f);
  ASSERT_TRUE(d.click("workbench/align"));
  waitForAlign(d);
  ASSERT_TRUE(d.app->state().workbench.figures.is_object()) << d.app->state().workbench.align_message;
  d.scrollTo("workbench/accept");
  d.frames(3);
  const GizmoFrame f = handleFrame(d);
  ImGui::GetIO().MousePos = windowPixel(d, f.centre + 0.6f * f.arrow_length * f.axes.col(0));
  d.frames(3);
  EXPECT_EQ(d.app->state().workbench.gizmo_hover, GizmoPart::AxisX);
  std::printf("handle: x nudge %.4f m by the arrow, at pixel %.0f,%.0f, arrow %.3f m\n", nudged,
              windowPixel(d, f.centre).x, windowPixel(d, f.centre).y, f.arrow_length);
  d.captureWindow(png);
}

}  // namespace
}  // namespace mapstation::gui
