#pragma once
// The View panel's overlay toggles (#18, overlays.hpp): grid, plan path, trajectory, loop edges,
// kept in PanelState::overlays. Hit boxes view/overlay/grid, .../plan, .../trajectory, .../loops.
#include "mapstation/gui/panels.hpp"

namespace mapstation::gui {

void drawOverlayToggles(const PanelContext& context, PanelState& state);

}  // namespace mapstation::gui
