// The scan list's show / hide / isolate widgets. They change PanelState::scan_visibility only:
// the 3D view leaves hidden scans out, the session is untouched.
#include <imgui.h>

#include <string>

#include "mapstation/gui/scan_visibility.hpp"
#include "mapstation/gui/scan_visibility_ui.hpp"
#include "panel_widgets.hpp"

namespace mapstation::gui {

void drawScanVisibilityBar(const session::Session& session, PanelState& state) {
  ScanVisibility& v = state.scan_visibility;
  const std::size_t hidden = v.hiddenCount(session);
  ImGui::BeginDisabled(hidden == 0);
  if (ImGui::SmallButton("show all")) v.showAll();
  record(state, "session/scans/show_all");
  ImGui::EndDisabled();
  tooltip("show every scan again (hiding is a display setting: export and flatten use every scan)");
  ImGui::SameLine();
  if (hidden == 0) {
    ImGui::TextDisabled("all %zu scans shown", session.scans.size());
  } else {
    ImGui::Text("%zu of %zu scans hidden", hidden, session.scans.size());
  }
  record(state, "session/scans/hidden_count");
}

void drawScanRowVisibility(const session::Session& session, session::ScanId id, PanelState& state) {
  ScanVisibility& v = state.scan_visibility;
  const std::string name = "session/scan/" + std::to_string(id);
  ImGui::PushID(static_cast<int>(id));
  ImGui::PushStyleVar(ImGuiStyleVar_FramePadding, ImVec2(2.f, 0.f));  // row height: the list stays dense
  bool shown = v.shown(id);
  if (ImGui::Checkbox("##shown", &shown)) v.setShown(id, shown);
  record(state, name + "/shown");
  tooltip(shown ? "shown: click to hide this scan in the 3D view" : "hidden: click to show this scan");
  ImGui::SameLine();
  const bool only = v.isolated(session, id);
  ImGui::BeginDisabled(only);
  if (ImGui::SmallButton("only")) v.isolate(session, id);
  record(state, name + "/isolate");
  ImGui::EndDisabled();
  tooltip(only ? "this is the only scan shown (show all brings the others back)" : "isolate: show only this scan");
  ImGui::PopStyleVar();
  ImGui::PopID();
  ImGui::SameLine();
}

}  // namespace mapstation::gui
