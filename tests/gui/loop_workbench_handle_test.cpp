// The loop workbench's move / rotate handle (#18), driven through the GUI test driver as the
// operator uses it: the mouse on its parts in the 3D view, what it draws (pixels), the nudge it
// makes, Align from it and the undo.
#include <gtest/gtest.h>
#include <imgui.h>

#include <cmath>
#include <utility>
#include <vector>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include "gui_test_session.hpp"
#include "loop_workbench_test_support.hpp"
#include "test_data.hpp"

namespace mapstation::gui {
namespace {

using namespace workbench_test;
using session::LoopStatus;

TEST(LoopWorkbench, TheHandleIsDrawnAtTheSourceAndLightsUnderTheCursor) {
  const auto dir = test::freshTempDir("wb_handle_draw");
  test::makeGuiTestSession(dir, 3, 1, [](session::Session& s) { s.loop_closures[0].measurement = offGuess(); });
  Driver d(test::guiTestPipeline(), test::ClickScroll::IntoPanel);
  openWorkbenchOn(d, dir);
  const GizmoFrame f = handleFrame(d);
  // At the source's centre as drawn: the mean of its points, placed by the target's pose times the
  // loop's measurement.
  const auto& s = d.app->session();
  const auto loop = *s.findLoop(1);
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  const auto points = d.app->clouds().get(loop.to);
  for (const auto& p : *points) mean += p.head<3>().cast<double>();
  mean /= static_cast<double>(points->size());
  const Eigen::Vector3d drawn = *s.findScan(loop.from)->bestPose() * loop.measurement * mean;
  EXPECT_TRUE(f.centre.isApprox(drawn.cast<float>(), 1e-4f)) << f.centre.transpose() << " vs " << drawn.transpose();
  EXPECT_GT(mean.norm(), 0.1) << "the centre is not the sensor's origin";
  const ImVec2 c = windowPixel(d, f.centre);
  ASSERT_TRUE(inView(d, c)) << c.x << "," << c.y;
  const Renderer& r = d.app->renderer();
  auto image = r.readColor();
  const int radius = static_cast<int>(kGizmoRingScale * 1.1f * std::hypot(windowPixel(d, f.centre + f.arrow_length * f.axes.col(0)).x - c.x,
                                                                         windowPixel(d, f.centre + f.arrow_length * f.axes.col(0)).y - c.y)) + 10;
  EXPECT_GT(colorNear(image, r.width(), r.height(), c, radius, gizmo_color::kAxisX), 40u);
  EXPECT_GT(colorNear(image, r.width(), r.height(), c, radius, gizmo_color::kAxisY), 40u);
  EXPECT_GT(colorNear(image, r.width(), r.height(), c, radius, gizmo_color::kAxisZ), 40u);
  EXPECT_GT(colorNear(image, r.width(), r.height(), c, radius, gizmo_color::kYawRing), 150u);
  EXPECT_EQ(countColor(image, gizmo_color::kHighlight), 0u) << "nothing under the cursor";
  EXPECT_GT(colorNear(image, r.width(), r.height(), c, 3, Rgba{240, 240, 240, 255}), 4u) << "the pivot at the projected centre";
  EXPECT_EQ(countColor(image, gizmo_color::kAxisX), colorNear(image, r.width(), r.height(), c, radius, gizmo_color::kAxisX))
      << "the handle's pixels are all about the centre";

  // The cursor on the x arrow lights it (and only it); off the handle the colours come back.
  const std::size_t x_before = countColor(image, gizmo_color::kAxisX);
  ImGui::GetIO().MousePos = windowPixel(d, f.centre + 0.6f * f.arrow_length * f.axes.col(0));
  d.frames(2);
  EXPECT_EQ(d.app->state().workbench.gizmo_hover, GizmoPart::AxisX);
  image = r.readColor();
  EXPECT_GT(countColor(image, gizmo_color::kHighlight), 40u);
  EXPECT_LT(countColor(image, gizmo_color::kAxisX), x_before / 4);
  EXPECT_GT(countColor(image, gizmo_color::kYawRing), 150u);
  // On the ring: the ring lit instead.
  const Eigen::Vector3f ring = f.centre + kGizmoRingScale * f.arrow_length * (std::cos(2.5f) * f.axes.col(0) + std::sin(2.5f) * f.axes.col(1));
  ImGui::GetIO().MousePos = windowPixel(d, ring);
  d.frames(2);
  EXPECT_EQ(d.app->state().workbench.gizmo_hover, GizmoPart::YawRing);
  image = r.readColor();
  EXPECT_LT(countColor(image, gizmo_color::kYawRing), 20u);
  EXPECT_GT(countColor(image, gizmo_color::kHighlight), 150u);
  EXPECT_GE(countColor(image, gizmo_color::kAxisX), x_before * 9 / 10);
  ImGui::GetIO().MousePos = ImVec2(1270.f, 20.f);
  d.frames(2);
  EXPECT_EQ(d.app->state().workbench.gizmo_hover, GizmoPart::None);
  EXPECT_EQ(countColor(r.readColor(), gizmo_color::kHighlight), 0u);
  EXPECT_TRUE(d.app->stack().isClean()) << "hovering changes nothing";
}

TEST(LoopWorkbench, DraggingAnArrowMovesTheSourceAlongItInEveryOrientation) {
  const auto dir = test::freshTempDir("wb_handle_axes");
  test::makeGuiTestSession(dir, 3, 1, [](session::Session& s) { s.loop_closures[0].measurement = offGuess(); });
  Driver d(test::guiTestPipeline(), test::ClickScroll::IntoPanel);
  openWorkbenchOn(d, dir);
  const session::Pose3 measurement = d.app->session().findLoop(1)->measurement;
  const auto image_before = d.app->renderer().readColor();
  const GizmoFrame before = handleFrame(d);
  dragArrow(d, 0, 0.5f);
  d.frames(2);
  EXPECT_NE(d.app->renderer().readColor(), image_before) << "the source is drawn where it was dragged";
  EXPECT_TRUE(d.app->session().findLoop(1)->measurement.isApprox(measurement)) << "only Align or Accept applies it";
  // The handle followed the source, along the target's x axis.
  const float moved = d.app->state().workbench.nudge[0];
  EXPECT_TRUE(handleFrame(d).centre.isApprox(before.centre + moved * before.axes.col(0), 1e-4f));
  // Other orientations of the workbench's camera: turned, from low, from high, from the top.
  OrbitCamera& camera = d.app->camera();
  const OrbitCamera framed = camera;
  for (const auto& [yaw, pitch] : std::vector<std::pair<float, float>>{{0.4f, 0.35f}, {2.6f, 0.9f}, {-0.9f, 1.3f}}) {
    SCOPED_TRACE(testing::Message() << "yaw " << yaw << " pitch " << pitch);
    camera = framed;
    camera.yaw = yaw;
    camera.pitch = pitch;
    camera.target = handleFrame(d).centre;  // the handle in the middle of the view
    d.frames(2);
    d.app->state().workbench.nudge = {0.f, 0.f, 0.f, 0.f};
    d.frames(1);
    camera.target = handleFrame(d).centre;
    d.frames(1);
    dragArrow(d, 0, 0.4f);
    dragArrow(d, 1, -0.5f);
    dragArrow(d, 2, 0.3f);
  }
  camera = framed;
  camera.target = handleFrame(d).centre;
  camera.topView();
  d.frames(2);
  d.app->state().workbench.nudge = {0.f, 0.f, 0.f, 0.f};
  d.frames(2);
  dragArrow(d, 0, -0.6f);
  dragArrow(d, 1, 0.6f);
}

TEST(LoopWorkbench, TheRingTurnsTheSourceAndAlignStartsFromTheHandlesGuess) {
  const auto dir = test::freshTempDir("wb_handle_ring_align");
  const session::Pose3 guess = offGuess();
  test::makeGuiTestSession(dir, 3, 1, [&guess](session::Session& s) { s.loop_closures[0].measurement = guess; });
  Driver d(test::guiTestPipeline(), test::ClickScroll::IntoPanel);
  openWorkbenchOn(d, dir);
  // The ring: grabbed at 150 degrees, dragged to 170: the yaw only, by 20 degrees.
  const GizmoFrame f = handleFrame(d);
  auto ringPixel = [&](float deg) {
    const float a = deg * static_cast<float>(M_PI) / 180.f;
    return windowPixel(d, f.centre + kGizmoRingScale * f.arrow_length * (std::cos(a) * f.axes.col(0) + std::sin(a) * f.axes.col(1)));
  };
  ASSERT_TRUE(inView(d, ringPixel(150.f)) && inView(d, ringPixel(170.f)));
  const OrbitCamera camera = d.app->camera();
  // Live while the button is still down: halfway, the yaw (its field) reads 10 degrees and the
  // source is drawn turned.
  const auto image_start = d.app->renderer().readColor();
  ImGuiIO& io = ImGui::GetIO();
  io.MousePos = ringPixel(150.f);
  d.frame();
  io.MouseDown[0] = true;
  d.frame();
  io.MousePos = ringPixel(160.f);
  d.frames(2);
  EXPECT_NEAR(d.app->state().workbench.nudge[3], 10.f, 0.5f);
  EXPECT_EQ(d.app->state().workbench.gizmo_drag.part, GizmoPart::YawRing);
  EXPECT_NE(d.app->renderer().readColor(), image_start);
  io.MouseDown[0] = false;
  d.frame();
  d.app->state().workbench.nudge = {0.f, 0.f, 0.f, 0.f};
  d.frames(2);
  dragMouse(d, ringPixel(150.f), ringPixel(170.f));
  auto nudge = d.app->state().workbench.nudge;
  EXPECT_NEAR(nudge[3], 20.f, 0.5f);
  EXPECT_EQ(nudge[0], 0.f);
  EXPECT_EQ(nudge[1], 0.f);
  EXPECT_EQ(nudge[2], 0.f);
  EXPECT_FLOAT_EQ(d.app->camera().yaw, camera.yaw);
  // The ring turns about the source's origin: the handle stays where it was.
  EXPECT_TRUE(handleFrame(d).centre.isApprox(f.centre, 1e-5f));
  // Then the x arrow, in the turned view (the axes are the target's: the arrow did not turn).
  dragArrow(d, 0, 0.5f);
  nudge = d.app->state().workbench.nudge;
  EXPECT_GT(nudge[0], 0.f);
  EXPECT_NEAR(nudge[3], 20.f, 0.5f);

  // Align from there: the nudge becomes one undoable edit, Align starts from it.
  ASSERT_TRUE(d.click("workbench/align"));
  waitForAlign(d);
  const auto& wb = d.app->state().workbench;
  ASSERT_TRUE(wb.align_start.has_value()) << wb.align_message;
  const session::Pose3 expected_start = nudgedMeasurement(guess, nudge, wb.pivot);
  const Eigen::Matrix4d start = Eigen::Map<const Eigen::Matrix4d>(wb.align_start->data());
  EXPECT_TRUE(start.isApprox(expected_start.matrix(), 1e-6)) << "Align started from the handle's guess";
  EXPECT_FALSE(start.isApprox(guess.matrix(), 1e-3));
  EXPECT_EQ(d.app->stack().undoLabel(), "align loop 1");
  EXPECT_EQ(wb.nudge, (std::array<float, 4>{0.f, 0.f, 0.f, 0.f})) << "the nudge is in the session now";
  d.key(GLFW_KEY_Z, true);
  EXPECT_EQ(d.app->stack().undoLabel(), "nudge loop 1");
  EXPECT_TRUE(d.app->session().findLoop(1)->measurement.matrix().isApprox(expected_start.matrix(), 1e-9));
  d.key(GLFW_KEY_Z, true);
  EXPECT_TRUE(d.app->session().findLoop(1)->measurement.isApprox(guess)) << "undo returns the guess";
  EXPECT_TRUE(d.app->stack().isClean());
}

}  // namespace
}  // namespace mapstation::gui
