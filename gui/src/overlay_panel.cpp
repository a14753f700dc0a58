// The overlay toggles of the View panel (see overlay_panel.hpp and overlays.hpp).
#include "overlay_panel.hpp"

#include <imgui.h>

#include "panel_widgets.hpp"

namespace mapstation::gui {

void drawOverlayToggles(const PanelContext& c, PanelState& state) {
  Overlays& o = state.overlays;
  ImGui::TextUnformatted("overlays:");
  ImGui::SameLine();
  ImGui::Checkbox("grid", &o.grid);
  record(state, "view/overlay/grid");
  tooltip("the grid map under the points of the map view (the grid and plan views always show it)");
  ImGui::SameLine();
  ImGui::Checkbox("plan path", &o.plan);
  record(state, "view/overlay/plan");
  tooltip("the plan's path in the map view (the plan view always shows it, the grid view never)");
  ImGui::SameLine();
  ImGui::Checkbox("trajectory", &o.trajectory);
  record(state, "view/overlay/trajectory");
  tooltip("the trajectory line of the map, plan and loops views");
  ImGui::SameLine();
  ImGui::Checkbox("loops", &o.loop_edges);
  record(state, "view/overlay/loops");
  tooltip("every loop closure over the map view's points (green accepted, orange proposed, red rejected); "
          "the selected loop is drawn anyway");
  if (c.has_session && c.files) {
    const bool map = state.view == View::Map;
    if (map && o.grid && !c.files->grid) ImGui::TextDisabled("no grid map yet (run flatten)");
  }
}

}  // namespace mapstation::gui
