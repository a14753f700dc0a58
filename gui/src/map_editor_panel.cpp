// The grid editor section of the Map panel. It only sets the tool and the brush radius and asks
// for the polygon to be closed or cancelled; MapEditor (driven by GuiApp) does the editing.
#include <imgui.h>

#include <algorithm>

#include "mapstation/gui/map_editor_ui.hpp"
#include "mapstation/gui/panel_state.hpp"

namespace mapstation::gui {
namespace {

void recordItem(PanelState& state, const std::string& name) {
  const ImVec2 a = ImGui::GetItemRectMin(), b = ImGui::GetItemRectMax();
  state.hit_boxes[name] = {a.x, a.y, b.x, b.y};
}

constexpr float kMaxBrushRadius = 3.0f;  // metres: wider strokes are what the polygon is for

struct ToolRow {
  GridTool tool;
  const char* label;
  const char* help;
};

}  // namespace

void drawGridEditorPanel(PanelState& state) {
  GridEditorUi& ui = state.editor;
  ImGui::Separator();
  if (ui.scroll_into_view) {
    ImGui::SetScrollHereY(0.0f);
    ui.scroll_into_view = false;
  }
  ImGui::TextUnformatted("Edit the grid");
  if (!ui.has_grid) {
    ImGui::TextDisabled("%s", ui.problem.empty() ? "no grid map" : ui.problem.c_str());
    return;
  }
  static const ToolRow rows[] = {
      {GridTool::Navigate, "navigate", "the mouse moves the camera and picks"},
      {GridTool::Obstacle, "obstacle", "brush: cells become occupied"},
      {GridTool::Free, "free", "brush: cells become free"},
      {GridTool::Unknown, "unknown", "brush: cells become unknown (not observed)"},
      {GridTool::Restore, "eraser", "brush: cells go back to the map as it was opened (the flatten result or the last save)"},
      {GridTool::NoGoBrush, "no-go brush", "brush on the no-go layer (kept apart from the grid, saved as <map>.nogo.png)"},
      {GridTool::NoGoEraser, "no-go eraser", "brush that clears no-go cells"},
      {GridTool::NoGoPolygon, "no-go polygon", "click vertices in the view; Enter, double-click or Close fills it; Esc cancels"},
  };
  // Grid lock (#18): while a job reads or replaces the grid, the tools wait (the choice is kept).
  const bool locked = !ui.locked.empty();
  if (locked) {
    ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(1.f, 0.7f, 0.3f, 1.f));
    ImGui::TextWrapped("%s", ui.locked.c_str());
    ImGui::PopStyleColor();
    recordItem(state, "editor/locked");
  }
  int i = 0;
  for (const auto& row : rows) {
    if (i % 3 != 0) ImGui::SameLine();
    ++i;
    const GridTool before = ui.tool;
    ImGui::BeginDisabled(locked && row.tool != GridTool::Navigate);
    if (ImGui::RadioButton(row.label, ui.tool == row.tool)) ui.tool = row.tool;
    ImGui::EndDisabled();
    recordItem(state, std::string("editor/tool/") + gridToolName(row.tool));
    if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled)) ImGui::SetTooltip("%s", locked ? ui.locked.c_str() : row.help);
    if (ui.tool != before && ui.tool != GridTool::Navigate && (state.view == View::Graph || state.view == View::Loops)) {
      state.view = View::Grid;  // the grid is hidden under graphs and loops
      state.request_frame = true;
    }
  }
  ImGui::SetNextItemWidth(180.f);
  // AlwaysClamp: a value typed after Ctrl+click stays in the range too (#18: 150000 was taken).
  ImGui::SliderFloat("brush radius (m)", &ui.brush_radius, 0.0f, kMaxBrushRadius, "%.2f", ImGuiSliderFlags_AlwaysClamp);
  ui.brush_radius = std::clamp(ui.brush_radius, 0.0f, kMaxBrushRadius);  // also a radius set from code
  recordItem(state, "editor/radius");
  if (ui.tool == GridTool::NoGoPolygon) {
    ImGui::BeginDisabled(ui.polygon_vertices < 3 || locked);
    if (ImGui::Button("Close polygon")) ui.close_polygon = true;
    recordItem(state, "editor/close_polygon");
    ImGui::EndDisabled();
    ImGui::SameLine();
    ImGui::BeginDisabled(ui.polygon_vertices == 0);
    if (ImGui::Button("Cancel polygon")) ui.cancel_polygon = true;
    recordItem(state, "editor/cancel_polygon");
    ImGui::EndDisabled();
    ImGui::SameLine();
    ImGui::Text("%zu vertices", ui.polygon_vertices);
  }
  ImGui::Text("%d x %d cells at %.2f m, %zu no-go", ui.width, ui.height, ui.resolution, ui.nogo_cells);
  if (ui.cursor) {
    ImGui::Text("cursor %.2f, %.2f m%s", ui.cursor->x(), ui.cursor->y(), ui.stroking ? "  (painting)" : "");
  } else {
    ImGui::TextDisabled("%s", ui.tool == GridTool::Navigate ? "pick a tool to edit in the view" : "move the mouse over the grid");
  }
}

}  // namespace mapstation::gui
