#pragma once
// The loop closure workbench (#18): one loop's two scans alone in the 3D view (the map hidden),
// the source scan placed by the start guess ("before ICP") or by the registration result ("after
// ICP"), a hand nudge of the source before Align (numeric x / y / z / yaw widgets, the move /
// rotate handle over the source (loop_workbench_gizmo.hpp) and Ctrl+drag in the view), Align through the on-demand "align" step from the nudged guess, and the result's
// figures (fitness, inlier RMSE, information, ...) shown before Accept / Reject.
//
// The nudge is only UI state until Align or Accept: then it becomes one undoable edit ("nudge
// loop N", the loop's measurement moved by it), so the align step starts from it unchanged.
// Leaving the workbench puts the camera back where it was.
#include <array>
#include <cstdint>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "mapstation/gui/camera.hpp"
#include "mapstation/gui/loop_workbench_gizmo.hpp"
#include "mapstation/gui/scene.hpp"
#include "mapstation/session/session.hpp"

namespace mapstation::gui {

class DisplayCloudCache;
struct PanelContext;
struct PanelState;
struct UiCommands;

struct LoopWorkbenchState {
  std::optional<session::LoopId> loop;  // open on this loop (nullopt: closed)
  bool show_after = true;               // with a result: the ICP result, else the start guess
  // The hand nudge of the source (the loop's `to` scan), in the target (`from`) scan's frame:
  // x, y, z in metres added to its position, yaw in degrees about its centre (`pivot`).
  std::array<float, 4> nudge{0.f, 0.f, 0.f, 0.f};
  // The source scan's centre in its own frame (the mean of its display points, set by the view):
  // where the handle is drawn and what the yaw turns about, so a scan seen from its sensor's
  // edge (a forward-looking LiDAR) turns in place instead of swinging round the sensor.
  std::array<float, 3> pivot{0.f, 0.f, 0.f};

  // Align: queued (the nudge edit goes first, the step starts on the next frame), then running.
  bool align_queued = false;
  bool align_requested = false;
  std::uint64_t align_run_before = 0;  // TaskProgress::run before the start
  int align_wait_frames = 0;           // frames since the request without a new run (refused)
  // (Plain numbers, column-major 4x4, not Eigen members: PanelState's layout must not depend on
  // a translation unit's alignment flags.)
  std::optional<std::array<double, 16>> align_start;   // the measurement Align started from
  std::optional<std::array<double, 16>> align_result;  // the measurement it produced
  nlohmann::json figures;     // the align step's figures for this loop (null before a run)
  std::string align_message;  // its summary, or why it did not run

  // The move / rotate handle at the source: the part under the cursor, the drag in progress.
  GizmoPart gizmo_hover = GizmoPart::None;
  GizmoDrag gizmo_drag;  // part None: no drag

  // The view to put back when the workbench closes.
  bool was_open = false;
  OrbitCamera saved_camera;
};

// The guess the workbench shows and Align starts from: the loop's measurement with the nudge,
// the yaw about `pivot` (a point of the source's frame, which only the translation moves).
session::Pose3 nudgedMeasurement(const session::Pose3& measurement, const std::array<float, 4>& nudge,
                                 const std::array<float, 3>& pivot = {0.f, 0.f, 0.f});
bool hasNudge(const LoopWorkbenchState& wb);
// Where the handle is drawn: the source scan's centre as shown (the pivot of the yaw nudge), along
// the target scan's axes (the nudge's frame), sized for the camera. Nullopt: nothing to place it by.
std::optional<GizmoFrame> workbenchGizmoFrame(const session::Session& session, const LoopWorkbenchState& wb,
                                              const OrbitCamera& camera);

// The workbench section of the Loops panel: Open for the selected loop, then (while open) the
// before/after toggle, the nudge widgets, Align, the figures, Accept / Reject and Leave.
void drawLoopWorkbenchPanel(const PanelContext& context, PanelState& state, UiCommands& commands);

// The handle in the 3D view: a left drag on an arrow moves the source along that axis, on the
// ring turns it (yaw); Ctrl+left drag moves it in the ground plane (screen directions),
// Ctrl+Shift+left drag turns it. True when it took the mouse (the camera must not move).
bool handleLoopWorkbenchDrag(const session::Session& session, PanelState& state, const OrbitCamera& camera,
                             int viewport_height);

// The workbench's scene and its entry / exit: while a loop is open, the two scans alone (target
// magenta, source cyan, every point); on opening the camera is saved and the pair framed, on
// closing the camera comes back.
class LoopWorkbenchView {
 public:
  // Null when the workbench is closed (the session scene is drawn).
  const Scene* update(const session::Session& session, const DisplayCloudCache& clouds, PanelState& state,
                      OrbitCamera& camera);

 private:
  Scene scene_;
  std::array<float, 6> link_ends_{};  // the line joining the two origins, as last drawn
  std::uint64_t link_revision_ = 0;
  const DisplayPoints* pivot_of_ = nullptr;  // the source cloud `pivot` was taken from
  std::array<float, 14> gizmo_drawn_{};  // the handle's centre, axes, size and highlight, as last drawn
  std::uint64_t gizmo_revision_ = 0;
};

}  // namespace mapstation::gui
