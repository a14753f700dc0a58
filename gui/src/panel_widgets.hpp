#pragma once
// Small helpers the panels share: the hit box of the last widget (the synthetic-input tests and the
// window smoke test click by name) and a tooltip that shows on disabled widgets too.
#include <imgui.h>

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

}  // namespace mapstation::gui
