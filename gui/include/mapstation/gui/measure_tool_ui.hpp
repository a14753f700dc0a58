#pragma once
// Measure's widgets (#18): the View panel's button, the window with the picked coordinates and
// the distance, the labels over the 3D view, and the click that picks in measure mode. The logic
// is measure_tool.hpp's; these only read ImGui's input and draw.
#include "mapstation/gui/camera.hpp"
#include "mapstation/gui/panel_state.hpp"
#include "mapstation/session/session.hpp"

namespace mapstation::gui {

// Enters or leaves measure mode (entering ends Add-loop mode: both take the 3D view's clicks).
void toggleMeasureMode(PanelState& state);

// "Measure (M)" in the View panel; disabled without a session.
void drawMeasureButton(bool has_session, PanelState& state);

// Each frame, after the 3D view's own input and before ImGui renders: in measure mode a click
// (`mouse_free`: no panel wants the mouse and no grid tool is on) picks a point, and the window
// and the labels are drawn. `width` x `height`: the framebuffer the 3D view is rendered into.
void drawMeasureTool(const session::Session& session, PanelState& state, const OrbitCamera& camera, int width, int height,
                     bool mouse_free);

}  // namespace mapstation::gui
