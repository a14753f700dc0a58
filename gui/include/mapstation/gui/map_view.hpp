#pragma once
// The 3D view's input: mouse drags move the camera, a click picks (through the renderer's id
// buffer) and becomes a selection or, in Add-loop mode, the pair of an AddLoop command.
#include "mapstation/gui/camera.hpp"
#include "mapstation/gui/panel_state.hpp"
#include "mapstation/gui/renderer.hpp"
#include "mapstation/session/session.hpp"

namespace mapstation::gui {

// Reads ImGui's mouse state for this frame; call only when ImGui does not want the mouse.
void handleMapViewInput(const session::Session& session, const Renderer& renderer, OrbitCamera& camera,
                        PanelState& state, UiCommands& commands);

// What a pick means for the operator: selection, Add-loop progress, or a log line.
void applyPick(const session::Session& session, const Pick& pick, PanelState& state, UiCommands& commands);

}  // namespace mapstation::gui
