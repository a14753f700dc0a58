#pragma once
// The session panel's per-scan show / hide / isolate widgets (scan_visibility.hpp).
#include "mapstation/gui/panel_state.hpp"
#include "mapstation/session/session.hpp"

namespace mapstation::gui {

// Above the scan list: "show all" and how many scans are hidden.
void drawScanVisibilityBar(const session::Session& session, PanelState& state);
// At the start of a scan's row: its shown checkbox and "only" (isolate), then SameLine for the
// row's own label.
void drawScanRowVisibility(const session::Session& session, session::ScanId id, PanelState& state);

}  // namespace mapstation::gui
