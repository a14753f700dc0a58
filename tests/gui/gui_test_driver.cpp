#include "gui_test_driver.hpp"

#include <gtest/gtest.h>
#include <imgui_internal.h>  // only to open the Odometry header, which records no hit box

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <thread>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>  // key numbers (the headless platform maps keys like the GLFW backend)

#include "mapstation/gui/map_editor.hpp"

namespace mapstation::test {
namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

class SlowOdometryStep : public pipeline::Step {
 public:
  explicit SlowOdometryStep(SlowOdometry slow) : slow_(slow) {}
  std::string name() const override { return "odometry"; }
  nlohmann::json options() const override { return nlohmann::json::object(); }
  pipeline::StepResult run(const session::Session& snapshot, pipeline::Progress& progress) override {
    for (int i = 0; i < slow_.units; ++i) {
      pipeline::throwIfCancelled(progress);
      progress.report(static_cast<double>(i) / slow_.units, "unit " + std::to_string(i));
      std::this_thread::sleep_for(std::chrono::milliseconds(slow_.unit_ms));
    }
    session::SessionPatch patch;
    for (const auto& scan : snapshot.scans) {
      if (!scan.odometry) continue;
      session::Pose3 p = *scan.odometry;
      p.translation().z() += slow_.dz;
      patch.poses[session::PoseSet::Odometry][scan.id] = p;
    }
    pipeline::StepResult result;
    result.command = session::makePatchCommand("odometry", std::move(patch));
    result.summary.text = "slow test step";
    return result;
  }

 private:
  SlowOdometry slow_;
};

}  // namespace

pipeline::StepRegistry withSlowOdometry(pipeline::StepRegistry registry, SlowOdometry slow) {
  registry.implement("odometry", [slow](const nlohmann::json&) { return std::make_unique<SlowOdometryStep>(slow); });
  return registry;
}

pipeline::Pipeline guiTestPipeline(pipeline::StepRegistry registry) {
  pipeline::PipelineOptions options;
  options.save_after_each_step = false;
  return pipeline::Pipeline(std::move(registry), options);
}

GuiTestDriver::GuiTestDriver(pipeline::Pipeline pipeline, ClickScroll scroll)
    : app(std::make_unique<gui::GuiApp>(*context, gui::GuiPlatform::Headless, std::move(pipeline))), click_scroll(scroll) {}

double GuiTestDriver::frame() {
  const auto t0 = Clock::now();
  app->frame();
  return 1e3 * secondsSince(t0);
}

void GuiTestDriver::frames(int n) {
  for (int i = 0; i < n; ++i) frame();
}

bool GuiTestDriver::has(const std::string& widget) const { return app->state().hit_boxes.count(widget) > 0; }

std::array<float, 4> GuiTestDriver::box(const std::string& widget) const {
  const auto& boxes = app->state().hit_boxes;
  const auto it = boxes.find(widget);
  if (it == boxes.end()) {
    ADD_FAILURE() << "no widget '" << widget << "' was drawn";
    return {-1, -1, -1, -1};
  }
  return it->second;
}

ImVec2 GuiTestDriver::centre(const std::string& widget) const {
  const auto b = box(widget);
  return ImVec2(0.5f * (b[0] + b[2]), 0.5f * (b[1] + b[3]));
}

void GuiTestDriver::clickAt(ImVec2 pixel) {
  ImGuiIO& io = ImGui::GetIO();
  io.MousePos = pixel;
  frame();
  io.MouseDown[0] = true;
  frame();
  io.MouseDown[0] = false;
  frame();
}

bool GuiTestDriver::click(const std::string& widget) {
  if (click_scroll == ClickScroll::IntoPanel) scrollTo(widget);
  if (!has(widget)) {
    ADD_FAILURE() << "no widget '" << widget << "' was drawn";
    return false;
  }
  const ImVec2 c = centre(widget);
  if (std::getenv("MAPSTATION_GUI_TEST_VERBOSE")) std::printf("click %s at %.0f,%.0f\n", widget.c_str(), c.x, c.y);
  clickAt(c);
  return true;
}

void GuiTestDriver::scrollTo(const std::string& widget) {
  ImGuiIO& io = ImGui::GetIO();
  const float bottom = static_cast<float>(kHeight) - kLogHeight - 10.f;
  for (int i = 0; i < 80; ++i) {
    if (has(widget)) {
      const auto b = box(widget);
      if (b[1] > 30 && b[3] < bottom) break;
      io.MouseWheel = b[3] >= bottom ? -1.0f : 1.0f;
    } else {
      io.MouseWheel = -1.0f;
    }
    // Over the panel's right margin (its scrollbar): a scrolling box under the cursor (a step's
    // parameter widgets, a table) would take the wheel for itself.
    io.MousePos = ImVec2(395, 300);
    frame();
    io.MouseWheel = 0;
    frame();
  }
}

bool GuiTestDriver::openSection(const std::string& step) {
  if (has(step + "/run")) return true;
  if (step == "odometry") {
    ImGuiWindow* window = ImGui::FindWindowByName("MapStation");
    if (!window) {
      ADD_FAILURE() << "no MapStation window";
      return false;
    }
    window->StateStorage.SetInt(window->GetID("Odometry"), 1);
    frames(2);
  } else {
    click("header/" + step);
  }
  if (has(step + "/run")) return true;
  ADD_FAILURE() << "the " << step << " section did not open";
  return false;
}

void GuiTestDriver::key(int code, bool ctrl, bool shift) {
  ImGuiIO& io = ImGui::GetIO();
  io.KeyCtrl = ctrl;
  io.KeyShift = shift;
  io.KeysDown[code] = true;
  // As the window's GLFW callback does: the event, and the key held through one frame.
  app->onKey(code, GLFW_PRESS, (ctrl ? GLFW_MOD_CONTROL : 0) | (shift ? GLFW_MOD_SHIFT : 0));
  frame();
  app->onKey(code, GLFW_RELEASE, 0);
  io.KeysDown[code] = false;
  frame();
  io.KeyCtrl = io.KeyShift = false;
}

void GuiTestDriver::tap(int code, bool ctrl) {
  const int mods = ctrl ? GLFW_MOD_CONTROL : 0;
  app->onKey(code, GLFW_PRESS, mods);
  app->onKey(code, GLFW_RELEASE, mods);
  frame();
}

void GuiTestDriver::captureWindow(const std::string& file) {
  setenv("MAPSTATION_CAPTURE", file.c_str(), 1);
  key(GLFW_KEY_F12);
}

FramesDrawn GuiTestDriver::waitForClouds(double timeout_s) {
  const auto t0 = Clock::now();
  FramesDrawn drawn;
  while ((app->cloudLoader().running() || app->clouds().size() == 0) && secondsSince(t0) < timeout_s) {
    drawn.max_frame_ms = std::max(drawn.max_frame_ms, frame());
    ++drawn.frames;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  frame();
  return drawn;
}

void GuiTestDriver::waitForJob(double timeout_s) {
  const auto t0 = Clock::now();
  while (app->jobs().running() && secondsSince(t0) < timeout_s) {
    frame();
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  frames(3);
}

ImVec2 GuiTestDriver::pixelOf(double x, double y) const {
  const Eigen::Vector3f world(static_cast<float>(x), static_cast<float>(y), static_cast<float>(app->mapEditor().gridZ()));
  const Eigen::Vector2f p = gui::worldToPixels(app->camera(), context->width(), context->height(), world);
  return ImVec2(p.x(), p.y());
}

int GuiTestDriver::stroke(const std::vector<Eigen::Vector2d>& path, double* max_frame_ms) {
  ImGuiIO& io = ImGui::GetIO();
  int n = 0;
  auto timed = [&] {
    const double ms = frame();
    if (max_frame_ms) *max_frame_ms = std::max(*max_frame_ms, ms);
    ++n;
  };
  io.MousePos = pixelOf(path.front().x(), path.front().y());
  timed();
  io.MouseDown[0] = true;
  timed();
  for (const auto& p : path) {
    io.MousePos = pixelOf(p.x(), p.y());
    timed();
  }
  io.MouseDown[0] = false;
  timed();
  return n;
}

void typeInto(GuiTestDriver& d, const std::string& widget, const std::string& text, bool enter) {
  d.click(widget);
  d.key(GLFW_KEY_A, /*ctrl=*/true);
  ImGuiIO& io = ImGui::GetIO();
  for (const char ch : text) {
    io.AddInputCharacter(static_cast<unsigned>(ch));
    d.frame();
  }
  if (enter) {
    io.KeysDown[GLFW_KEY_ENTER] = true;
    d.frame();
    io.KeysDown[GLFW_KEY_ENTER] = false;
    d.frames(2);
  }
}

}  // namespace mapstation::test
