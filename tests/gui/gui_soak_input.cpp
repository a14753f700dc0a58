// The soak's generic input (see gui_soak_actions.hpp): any drawn widget clicked, key taps, undo /
// redo, clicks and drags in the 3D view, and values typed into widgets (Ctrl+click), far out of
// their ranges.
#include <imgui.h>

#include <cstdio>
#include <cstdlib>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include "gui_soak_actions.hpp"
#include "mapstation/gui/map_editor.hpp"

namespace mapstation::test::soak {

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

void Soak::ctrlDrag(bool ctrl) {
  ImGuiIO& io = ImGui::GetIO();
  io.MousePos = inView();
  // Half the drags start beside a scan's origin (where its points are), the others anywhere.
  const auto& scans = d_.app->session().scans;
  const auto pose = scans.empty() ? std::nullopt : scans[static_cast<std::size_t>(pick(static_cast<int>(scans.size())))].bestPose();
  if (pose && pick(2)) {
    const Eigen::Vector2f px = gui::worldToPixels(d_.app->camera(), GuiTestDriver::kWidth, GuiTestDriver::kHeight,
                                                  Eigen::Vector3f(pose->translation().cast<float>()));
    io.MousePos = ImVec2(px.x() - 40.f, px.y() - 40.f);
  }
  io.KeyCtrl = ctrl;
  d_.frame();
  io.MouseDown[0] = true;
  d_.frame();
  const float dx = static_cast<float>(pick(61) - 30), dy = static_cast<float>(pick(61) - 30);
  for (int i = 0, n = 2 + pick(4); i < n; ++i) {
    io.MousePos.x += dx;
    io.MousePos.y += dy;
    d_.frame();
  }
  io.MouseDown[0] = false;
  d_.frame();
  io.KeyCtrl = false;
  d_.frame();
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

}  // namespace mapstation::test::soak
