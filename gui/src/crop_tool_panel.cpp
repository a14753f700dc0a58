// The Crop section of the main panel (see crop_tool.hpp): the tool, its scope, the selection and
// its deletion. The panel only asks (PanelState::crop); CropTool does it after the frame's input.
#include <imgui.h>

#include "mapstation/gui/crop_tool.hpp"
#include "mapstation/gui/panels.hpp"
#include "panel_widgets.hpp"

namespace mapstation::gui {

void drawCropPanel(const PanelContext& c, PanelState& state) {
  CropUi& crop = state.crop;
  ImGui::BeginDisabled(!c.has_session);
  // The tool button shows its state: highlighted while the left button draws boxes.
  const bool on = crop.active;
  if (on) ImGui::PushStyleColor(ImGuiCol_Button, ImGui::GetStyleColorVec4(ImGuiCol_ButtonActive));
  if (ImGui::Button(on ? "Crop tool: on (C)" : "Crop tool: off (C)")) crop.active = !crop.active;
  if (on) ImGui::PopStyleColor();
  record(state, "crop/tool");
  tooltip("with the tool on, a left drag in the 3D view selects the points drawn inside the box "
          "(right/middle or Shift+left drag pans, the wheel zooms)");
  ImGui::SameLine();
  ImGui::Checkbox("selected scan only", &crop.selected_scan_only);
  record(state, "crop/selected_only");
  tooltip("select only in the scan picked in the view or the scan list (else in every scan)");
  int shape = crop.polygon ? 1 : 0;
  ImGui::RadioButton("box", &shape, 0);
  record(state, "crop/box");
  ImGui::SameLine();
  ImGui::RadioButton("polygon", &shape, 1);
  record(state, "crop/polygon");
  tooltip("click the vertices; double-click, Enter or Close polygon selects, Esc cancels");
  crop.polygon = shape == 1;
  if (crop.polygon && crop.polygon_vertices > 0) {
    ImGui::SameLine();
    if (ImGui::Button("Close polygon")) crop.close_polygon = true;
    record(state, "crop/close_polygon");
    ImGui::SameLine();
    ImGui::Text("%zu vertices", crop.polygon_vertices);
  }
  if (crop.selected_points > 0) {
    ImGui::Text("%zu points selected in %zu %s", crop.selected_points, crop.selected_scans,
                crop.selected_scans == 1 ? "scan" : "scans");
  } else {
    ImGui::TextDisabled("%s", crop.status.empty() ? "nothing selected" : crop.status.c_str());
  }
  ImGui::BeginDisabled(crop.selected_points == 0 || c.job.running);
  if (ImGui::Button("Delete selected (Del)")) crop.delete_requested = true;
  record(state, "crop/delete");
  ImGui::EndDisabled();
  tooltip(c.job.running ? "a job is running: the crop waits until it has ended"
                        : "deletes the box's points of every scan it touched (one undo); export and flatten leave them out");
  ImGui::SameLine();
  ImGui::BeginDisabled(crop.selected_points == 0);
  if (ImGui::Button("Clear")) crop.clear_requested = true;
  record(state, "crop/clear");
  ImGui::EndDisabled();
  if (c.has_session && !c.session.point_deletions.empty()) {
    ImGui::TextDisabled("%zu crop volumes in the session (undo removes them)", c.session.point_deletions.size());
  }
  ImGui::EndDisabled();
}

}  // namespace mapstation::gui
