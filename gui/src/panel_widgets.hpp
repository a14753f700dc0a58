#pragma once
// Small helpers the panels share: the hit box of the last widget (the synthetic-input tests and the
// window smoke test click by name) and a tooltip that shows on disabled widgets too.
#include <imgui.h>

#include <algorithm>
#include <string>

#include "mapstation/gui/panel_state.hpp"

namespace mapstation::gui {

inline void record(PanelState& state, const std::string& name) {
  const ImVec2 a = ImGui::GetItemRectMin(), b = ImGui::GetItemRectMax();
  state.hit_boxes[name] = {a.x, a.y, b.x, b.y};
}

inline void tooltip(const char* text) {
  if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled)) ImGui::SetTooltip("%s", text);
}

// A key pressed this frame: held down at frame time (ImGui's key state) or tapped between two
// frames (the key events of state.keys_this_frame, which ImGui 1.86's key state would miss).
inline bool keyPressedThisFrame(const PanelState& state, int key) {
  if (ImGui::IsKeyPressed(key, false)) return true;
  return std::any_of(state.keys_this_frame.begin(), state.keys_this_frame.end(), [key](const KeyPress& k) { return k.key == key; });
}

}  // namespace mapstation::gui
