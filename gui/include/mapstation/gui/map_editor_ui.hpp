#pragma once
// What the Map panel's grid editor keeps between frames: the tool, the brush radius, the
// panel's requests, and what GuiApp reports back for the panel to show (UI state only; the
// grid itself lives in MapEditor, its edits on the session's CommandStack).
#include <Eigen/Core>
#include <cstddef>
#include <optional>
#include <string>

namespace mapstation::gui {

enum class GridTool {
  Navigate,     // the mouse moves the camera and picks, as without the editor
  Obstacle,     // brush: cells become occupied
  Free,         // brush: cells become free
  Unknown,      // brush: cells become unknown (not observed)
  Restore,      // eraser: cells go back to the grid as it was opened (flatten result or last save)
  NoGoBrush,    // brush on the no-go layer
  NoGoEraser,   // brush that clears the no-go layer
  NoGoPolygon,  // click vertices; Enter, double-click or "Close polygon" fills it as no-go
};
const char* gridToolName(GridTool tool);  // "navigate", "obstacle", ... (hit boxes, log lines)
bool isBrushTool(GridTool tool);

struct GridEditorUi {
  GridTool tool = GridTool::Navigate;
  float brush_radius = 0.25f;  // metres
  bool close_polygon = false, cancel_polygon = false;  // asked by the panel, done by MapEditor
  bool open_map_panel = false;  // once: expand the Map section and scroll to the editor
  bool scroll_into_view = false;

  // Reported by GuiApp each frame.
  bool has_grid = false;
  std::string problem;  // why the grid cannot be edited ("" when fine)
  int width = 0, height = 0;
  double resolution = 0.0;
  std::size_t nogo_cells = 0;
  std::size_t polygon_vertices = 0;
  bool stroking = false;
  std::optional<Eigen::Vector2d> cursor;  // map coordinates under the mouse
  // Grid lock (#18): why the grid cannot be edited now (a running job reads or replaces it; see
  // gridLockReason in step_inputs.hpp); "" when it can. While set, the tools wait and the mouse
  // navigates.
  std::string locked;
};

struct PanelState;
// The editor section of the Map panel (src/map_editor_panel.cpp): tools, brush radius, polygon
// buttons, what the grid holds. Hit boxes "editor/tool/<gridToolName>", "editor/radius",
// "editor/close_polygon", "editor/cancel_polygon".
void drawGridEditorPanel(PanelState& state);

}  // namespace mapstation::gui
