#pragma once
// The Crop tool of the 3D view (#18 "select and crop"): drag a box, the points drawn inside it
// (every scan, or the selected scan only) are highlighted, "Delete selected" turns the box into a
// crop edit of each scan it touched (session/point_deletions.hpp: a removal volume in the scan's
// own frame, one undoable Command), so export and every step leave those points out and the view
// stops drawing them.
//
// Box selection projects the points the renderer draws (the budget's prefix of each layer, under
// the ceiling cut, between the near and far planes; hidden scans are not in the scene) to the
// screen and tests the box; it is not a pick through the id buffer. The removal volume carries the
// ceiling cut too, so it takes nothing the view did not draw above it.
#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "mapstation/gui/camera.hpp"
#include "mapstation/gui/scene.hpp"
#include "mapstation/session/point_deletion.hpp"
#include "mapstation/session/session.hpp"

namespace mapstation::gui {

struct PanelState;
struct UiCommands;

// What the Crop section keeps between frames and what the tool reports back (PanelState::crop).
struct CropUi {
  bool active = false;               // the left button draws a box (C, or the Crop button)
  bool selected_scan_only = false;   // select in PanelState::selected_scan only
  bool polygon = false;              // the shape: a box (drag), or a polygon (clicks, closed by a
                                     // double-click, Enter or "Close polygon"; Esc cancels it)
  bool close_polygon = false;        // asked by the panel or the input, done by CropTool
  std::size_t polygon_vertices = 0;  // reported: the polygon being drawn
  bool delete_requested = false;     // "Delete selected" or the Delete key, done by CropTool
  bool clear_requested = false;
  // Reported by the tool.
  std::size_t selected_points = 0;   // drawn points inside the box
  std::size_t selected_scans = 0;
  std::string status;                // the last selection or why nothing was selected
};

// The selection of one box, as it was drawn: the points highlighted (world) and, per scan that had
// some, the removal volume in that scan's frame.
struct CropSelection {
  std::vector<Eigen::Vector3f> highlighted;
  std::vector<session::PointDeletion> deletions;
  std::size_t points = 0;  // drawn points inside the box (highlighted holds at most kMaxHighlighted)
};

// A box (pixels, top-left origin, any two corners) over the scene as `camera` draws it into a
// width x height framebuffer. Points of layers whose key is not `only_scan` (when given) are left
// out. Each scan's volume is the box's prism between the nearest and farthest selected depths of
// that scan, widened by `depth_margin` metres (the display points are voxel centroids: the file's
// points spread about them).
CropSelection selectInBox(const session::Session& session, const Scene& scene, const OrbitCamera& camera, int width,
                          int height, Eigen::Vector2f corner_a, Eigen::Vector2f corner_b,
                          std::optional<session::ScanId> only_scan, double depth_margin = 0.15);
// The same for any simple polygon (pixels, at least 3 vertices; even-odd inside test).
CropSelection selectInOutline(const session::Session& session, const Scene& scene, const OrbitCamera& camera, int width,
                              int height, const std::vector<Eigen::Vector2f>& outline,
                              std::optional<session::ScanId> only_scan, double depth_margin = 0.15);

class CropTool {
 public:
  static constexpr std::size_t kMaxHighlighted = 100000;  // drawn on top, copied each frame

  // The 3D view's mouse with the tool active (call only then, and when ImGui does not want the
  // mouse): left drag draws the box (its outline on ImGui's foreground), release selects it on
  // the next scene(); in polygon mode clicks add vertices and a double-click or Enter closes it;
  // right/middle drag or Shift+left drag pan, the wheel zooms about the cursor.
  void handleInput(OrbitCamera& camera, int framebuffer_width, int framebuffer_height, PanelState& state);
  // The panel's and the keys' requests: a Delete becomes the crop Command (into commands.edits),
  // refused with a log line while a job runs (its result would be stale).
  void takeRequests(bool job_running, PanelState& state, UiCommands& commands);
  // After the frame's scene is made: selects a released box against it, drops a selection the
  // session moved under (poses, scans, crop edits), and returns the scene to draw: `scene`
  // itself, or a copy with the highlighted points on top.
  const Scene& decorate(const session::Session& session, const Scene& scene, const OrbitCamera& camera, int width,
                        int height, PanelState& state);
  const CropSelection* selection() const { return selection_ ? &*selection_ : nullptr; }
  bool dragging() const { return drag_start_.has_value(); }
  void reset();

 private:
  void clear(PanelState& state);

  std::optional<Eigen::Vector2f> drag_start_, drag_end_;
  bool pending_ = false;  // a box released, selected at the next decorate()
  std::vector<Eigen::Vector2f> pending_outline_;  // its outline (framebuffer pixels)
  std::vector<Eigen::Vector2f> polygon_;          // the polygon being drawn
  bool skip_release_ = false;                     // the release of a double-click adds no vertex
  std::optional<CropSelection> selection_;
  session::Revisions selected_at_;  // the session revisions the selection was made at
  std::uint64_t highlight_revision_ = 0;
  Scene decorated_;
};

// The Crop section of the main panel (src/crop_tool_panel.cpp): the tool button, the scope, the
// selection, "Delete selected" (disabled while a job runs) and "Clear". Hit boxes "crop/tool",
// "crop/selected_only", "crop/box", "crop/polygon", "crop/close_polygon", "crop/delete", "crop/clear".
struct PanelContext;
void drawCropPanel(const PanelContext& context, PanelState& state);

// The display points of a scan without the points its crop edits delete (the same points when it
// has none). `revision` is raised so the renderer uploads the filtered points again.
std::shared_ptr<const DisplayPoints> withoutDeletedPoints(const session::Session& session, session::ScanId scan,
                                                          std::shared_ptr<const DisplayPoints> points,
                                                          std::uint64_t& revision);

}  // namespace mapstation::gui
