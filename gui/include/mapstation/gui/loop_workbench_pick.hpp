#pragma once
// Picks on the trajectory choose the nearest scan (#18, "Add loop" and selection, every view).
// A line strip's segment carries the id of one of its two ends (GL's provoking vertex), so a
// click near scan k on the segment k-1 .. k may read k-1 or k; the scan whose pose is nearest on
// the screen to the click, among the picked one and its neighbours along the trajectory, is meant.
#include "mapstation/gui/camera.hpp"
#include "mapstation/gui/pick_id.hpp"
#include "mapstation/session/session.hpp"

namespace mapstation::gui {

// For a Vertex pick: the nearest on screen of that scan and the scans before and after it in the
// session's order (with poses). Any other pick comes back unchanged. (px, py): the click, pixels
// of a width x height framebuffer, top-left origin.
Pick nearestScanOnTrajectory(const session::Session& session, const OrbitCamera& camera, int width, int height,
                             const Pick& pick, float px, float py);

}  // namespace mapstation::gui
