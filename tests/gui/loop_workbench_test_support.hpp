#pragma once
// What the loop workbench's GUI tests share (loop_workbench_test.cpp, loop_workbench_handle_test.cpp):
// pixel counts, the off guess of the test loop, waiting for Align, and the handle seen from the
// test: its frame, its pixels, mouse drags on it.
#include <gtest/gtest.h>
#include <imgui.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <thread>
#include <vector>

#include "gui_test_driver.hpp"
#include "mapstation/gui/loop_workbench.hpp"
#include "mapstation/gui/loop_workbench_gizmo.hpp"

namespace mapstation::gui::workbench_test {

using Driver = test::GuiTestDriver;

inline std::size_t countColor(const std::vector<std::uint8_t>& image, const Rgba& color) {
  std::size_t n = 0;
  for (std::size_t i = 0; i + 3 < image.size(); i += 4) {
    n += image[i] == color[0] && image[i + 1] == color[1] && image[i + 2] == color[2];
  }
  return n;
}

inline Rgba pixelAt(const std::vector<std::uint8_t>& image, int width, int x, int y) {
  const std::size_t i = (static_cast<std::size_t>(y) * width + x) * 4;
  return {image[i], image[i + 1], image[i + 2], image[i + 3]};
}

// A loop 20 cm and a few degrees off (the scans see one room, so the true T_from_to is the identity).
inline session::Pose3 offGuess() {
  session::Pose3 guess = session::Pose3::Identity();
  guess.translation() = Eigen::Vector3d(0.2, -0.1, 0.05);
  guess.linear() = Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return guess;
}

inline void waitForAlign(Driver& d) {
  for (int i = 0; i < 3000; ++i) {
    d.app->frame();
    const auto& wb = d.app->state().workbench;
    if (!wb.align_queued && !wb.align_requested && !d.app->jobs().running()) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  d.frames(2);
}

// The move / rotate handle (#18), as the operator uses it: the mouse on its parts in the 3D view.
inline GizmoScreen screenOf(Driver& d) {
  const Renderer& r = d.app->renderer();
  return {d.app->camera().viewProjection(r.width(), r.height()), r.width(), r.height()};
}

inline GizmoFrame handleFrame(Driver& d) {
  const auto f = workbenchGizmoFrame(d.app->session(), d.app->state().workbench, d.app->camera());
  EXPECT_TRUE(f.has_value());
  return f.value_or(GizmoFrame{});
}

inline ImVec2 windowPixel(Driver& d, const Eigen::Vector3f& world) {
  Eigen::Vector2f px(-1.f, -1.f);
  EXPECT_TRUE(projectToPixel(screenOf(d), world, px));
  return ImVec2(px.x(), px.y());
}

// In the 3D view: right of the panel, above the log.
inline bool inView(Driver& d, ImVec2 p) {
  return p.x > 430.f && p.x < d.app->renderer().width() - 5 && p.y > 30.f && p.y < d.app->renderer().height() - 160;
}

// Press at `from`, move to `to` over `steps` frames, release (a frame each).
inline void dragMouse(Driver& d, ImVec2 from, ImVec2 to, int steps = 8) {
  ImGuiIO& io = ImGui::GetIO();
  io.MousePos = from;
  d.frame();
  io.MouseDown[0] = true;
  d.frame();
  for (int i = 1; i <= steps; ++i) {
    const float t = static_cast<float>(i) / static_cast<float>(steps);
    io.MousePos = ImVec2(from.x + t * (to.x - from.x), from.y + t * (to.y - from.y));
    d.frame();
  }
  io.MouseDown[0] = false;
  d.frame();
}

// The count of `color` pixels within `radius` of `at`.
inline std::size_t colorNear(const std::vector<std::uint8_t>& image, int width, int height, ImVec2 at, int radius, const Rgba& color) {
  std::size_t n = 0;
  for (int y = std::max(0, static_cast<int>(at.y) - radius); y < std::min(height, static_cast<int>(at.y) + radius); ++y) {
    for (int x = std::max(0, static_cast<int>(at.x) - radius); x < std::min(width, static_cast<int>(at.x) + radius); ++x) {
      n += pixelAt(image, width, x, y) == color;
    }
  }
  return n;
}

inline void openWorkbenchOn(Driver& d, const std::filesystem::path& dir) {
  ASSERT_TRUE(d.app->openSession(dir));
  d.waitForClouds();
  d.click("loops/row/1");
  ASSERT_TRUE(d.click("workbench/open"));
  d.frames(3);
  ImGui::GetIO().MousePos = ImVec2(1270.f, 20.f);  // away from the handle
  d.frames(2);
}

// Drags arrow `i` from 0.6 of its length by `share` of its length along it: only component i of
// the nudge changes, by that distance; the camera stays.
inline void dragArrow(Driver& d, int i, float share) {
  const GizmoFrame f = handleFrame(d);
  const Eigen::Vector3f grabbed = f.centre + 0.6f * f.arrow_length * f.axes.col(i);
  const ImVec2 from = windowPixel(d, grabbed), to = windowPixel(d, grabbed + share * f.arrow_length * f.axes.col(i));
  ASSERT_TRUE(inView(d, from) && inView(d, to)) << from.x << "," << from.y << " -> " << to.x << "," << to.y;
  const auto start = d.app->state().workbench.nudge;
  const OrbitCamera camera = d.app->camera();
  dragMouse(d, from, to);
  const auto nudge = d.app->state().workbench.nudge;
  const float metres = share * f.arrow_length;
  // ImGui floors the mouse position: the press and the release are each up to a pixel off.
  const ImVec2 tip = windowPixel(d, f.centre + f.arrow_length * f.axes.col(i)), c = windowPixel(d, f.centre);
  const float metres_per_pixel = f.arrow_length / std::hypot(tip.x - c.x, tip.y - c.y);
  EXPECT_NEAR(nudge[i], start[i] + metres, 0.02f * std::abs(metres) + 1.5f * metres_per_pixel) << "axis " << i;
  for (int k = 0; k < 4; ++k) {
    if (k != i) {
      EXPECT_EQ(nudge[k], start[k]) << "axis " << i << " moved component " << k;
    }
  }
  EXPECT_FLOAT_EQ(d.app->camera().yaw, camera.yaw) << "the camera did not orbit";
  EXPECT_FLOAT_EQ(d.app->camera().pitch, camera.pitch);
  EXPECT_TRUE(d.app->camera().target.isApprox(camera.target));
  EXPECT_EQ(d.app->state().workbench.gizmo_drag.part, GizmoPart::None) << "released";
}

}  // namespace mapstation::gui::workbench_test
