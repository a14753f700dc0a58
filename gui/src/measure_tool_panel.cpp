// Measure's widgets: the button, the window, the labels over the 3D view and the picking click.
#include <imgui.h>

#include <cstdio>

#include "mapstation/gui/measure_tool.hpp"
#include "mapstation/gui/measure_tool_ui.hpp"
#include "panel_widgets.hpp"

namespace mapstation::gui {
namespace {

ImU32 imColor(const Rgba& c) { return IM_COL32(c[0], c[1], c[2], c[3]); }

// A text with a dark box behind it, centred at `at` (ImGui coordinates), recorded as `name`.
void drawLabel(ImDrawList* list, PanelState& state, const std::string& name, ImVec2 at, const std::string& text) {
  const ImVec2 size = ImGui::CalcTextSize(text.c_str());
  const ImVec2 a(at.x - 0.5f * size.x - 4.f, at.y - 0.5f * size.y - 2.f), b(at.x + 0.5f * size.x + 4.f, at.y + 0.5f * size.y + 2.f);
  list->AddRectFilled(a, b, IM_COL32(0, 0, 0, 200), 3.f);
  list->AddText(ImVec2(a.x + 4.f, a.y + 2.f), imColor(measure_palette::kMarker), text.c_str());
  state.hit_boxes[name] = {a.x, a.y, b.x, b.y};
}

void drawLabels(PanelState& state, const OrbitCamera& camera, int width, int height) {
  const MeasureState& m = state.measure;
  const ImGuiIO& io = ImGui::GetIO();
  const float sx = io.DisplayFramebufferScale.x > 0 ? io.DisplayFramebufferScale.x : 1.f;
  const float sy = io.DisplayFramebufferScale.y > 0 ? io.DisplayFramebufferScale.y : 1.f;
  // Under the windows, over the 3D picture (which is in the framebuffer before ImGui draws).
  ImDrawList* list = ImGui::GetBackgroundDrawList();
  auto toScreen = [&](const Eigen::Vector3d& world) -> std::optional<ImVec2> {
    const auto s = projectToScreen(camera, width, height, world.cast<float>());
    if (!s) return std::nullopt;
    return ImVec2(s->pixel.x() / sx, s->pixel.y() / sy);
  };
  for (std::size_t i = 0; i < m.points.size(); ++i) {
    if (const auto at = toScreen(m.points[i].world)) {
      drawLabel(list, state, "measure/marker/" + std::to_string(i + 1), ImVec2(at->x + 14.f, at->y - 12.f), std::to_string(i + 1));
    }
  }
  if (const auto d = measurement(m)) {
    if (const auto at = toScreen(0.5 * (m.points[0].world + m.points[1].world))) {
      char text[64];
      std::snprintf(text, sizeof text, "%.3f m", d->distance);
      drawLabel(list, state, "measure/label", *at, text);
    }
  }
}

void drawWindow(PanelState& state) {
  MeasureState& m = state.measure;
  const auto& vp = state.map_viewport;
  ImGui::SetNextWindowPos(ImVec2(vp[0] + 10.f, vp[1] + 10.f), ImGuiCond_Always);
  ImGui::SetNextWindowBgAlpha(0.85f);
  ImGui::Begin("Measure", nullptr,
               ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoCollapse | ImGuiWindowFlags_NoMove |
                   ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoFocusOnAppearing);
  const ImVec2 at = ImGui::GetWindowPos(), size = ImGui::GetWindowSize();
  state.hit_boxes["measure/window"] = {at.x, at.y, at.x + size.x, at.y + size.y};
  if (m.points.empty()) ImGui::TextUnformatted("click a map point (Esc or M leaves)");
  for (std::size_t i = 0; i < m.points.size(); ++i) {
    const MeasuredPoint& p = m.points[i];
    const std::string scan = p.scan ? "  scan " + std::to_string(*p.scan) : "";
    ImGui::Text("%zu: %s%s", i + 1, formatPoint(p.world).c_str(), scan.c_str());
    record(state, "measure/point/" + std::to_string(i + 1));
  }
  if (m.points.size() == 1) ImGui::TextDisabled("click a second point for the distance");
  if (const auto d = measurement(m)) {
    ImGui::Text("distance %.3f m", d->distance);
    record(state, "measure/distance");
    ImGui::Text("horizontal %.3f m, height %+.3f m", d->horizontal, d->height);
    record(state, "measure/horizontal");
  }
  if (!m.note.empty()) ImGui::TextColored(ImVec4(1, 0.8f, 0.3f, 1), "%s", m.note.c_str());
  if (ImGui::Button("Clear")) m.clear();
  record(state, "measure/clear");
  ImGui::SameLine();
  if (ImGui::Button("Done")) setMeasureActive(m, false);
  record(state, "measure/done");
  ImGui::End();
}

}  // namespace

void toggleMeasureMode(PanelState& state) {
  const bool on = !state.measure.active;
  setMeasureActive(state.measure, on);
  if (on) {
    state.adding_loop = false;
    state.add_loop_picks.clear();
  }
  state.addLog(LogLevel::Info, on ? "measure: click a map point (a second click gives the distance; Esc leaves)"
                                  : "measure: left");
}

void drawMeasureButton(bool has_session, PanelState& state) {
  ImGui::BeginDisabled(!has_session);
  const bool on = state.measure.active;
  if (on) ImGui::PushStyleColor(ImGuiCol_Button, ImGui::GetStyleColorVec4(ImGuiCol_ButtonActive));
  if (ImGui::Button(on ? "Measuring (M)" : "Measure (M)")) toggleMeasureMode(state);
  if (on) ImGui::PopStyleColor();
  record(state, "view/measure");
  ImGui::EndDisabled();
  tooltip("click a map point for its coordinates, a second one for the distance");
}

void drawMeasureTool(const session::Session& session, PanelState& state, const OrbitCamera& camera, int width, int height,
                     bool mouse_free) {
  MeasureState& m = state.measure;
  if (!m.active) return;
  followScanPoses(m, session);
  const ImGuiIO& io = ImGui::GetIO();
  // A click is a release close to where the button went down (a drag orbits, as in every mode).
  if (mouse_free && ImGui::IsMouseReleased(ImGuiMouseButton_Left) && io.MouseDragMaxDistanceSqr[ImGuiMouseButton_Left] < 16.f) {
    const Eigen::Vector2f cursor(io.MousePos.x * io.DisplayFramebufferScale.x, io.MousePos.y * io.DisplayFramebufferScale.y);
    const std::string line = measureClick(m, session, cursor);
    state.addLog(line.empty() ? LogLevel::Warning : LogLevel::Info, line.empty() ? "measure: " + m.note : line);
  }
  drawWindow(state);
  if (m.active) drawLabels(state, camera, width, height);
}

}  // namespace mapstation::gui
