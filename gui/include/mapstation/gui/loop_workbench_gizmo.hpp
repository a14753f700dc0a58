#pragma once
// The loop workbench's move / rotate handle (#18), as pure math: three axis arrows (x red, y
// green, z blue) and a yaw ring about z, drawn at the source scan's centre (the pivot of the yaw
// nudge) along the nudge's axes (the target scan's frame), at a constant size on the screen.
// Hit testing and dragging work in window pixels (top-left origin) through the view-projection
// matrix, so every camera (perspective, orthographic, any yaw and pitch) is handled alike.
// No GL and no session here: the workbench feeds it the frame and the mouse, the renderer draws
// the line layers it returns.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

#include "mapstation/gui/camera.hpp"
#include "mapstation/gui/scene.hpp"

namespace mapstation::gui {

enum class GizmoPart { None, AxisX, AxisY, AxisZ, YawRing };
const char* gizmoPartName(GizmoPart part);  // "none", "x", "y", "z", "yaw"

namespace gizmo_color {
constexpr Rgba kAxisX = {235, 50, 50, 255};
constexpr Rgba kAxisY = {50, 215, 70, 255};
constexpr Rgba kAxisZ = {50, 90, 255, 255};
constexpr Rgba kYawRing = {70, 120, 255, 255};   // about z: blue as the z arrow, a shade apart
constexpr Rgba kOutline = {10, 10, 14, 255};     // a dark edge round every part: readable over points
constexpr Rgba kHighlight = {255, 250, 110, 255};  // the part under the cursor, or the one dragged
}  // namespace gizmo_color

// Where the handle is and how big.
struct GizmoFrame {
  Eigen::Vector3f centre = Eigen::Vector3f::Zero();  // world
  Eigen::Matrix3f axes = Eigen::Matrix3f::Identity();  // columns: the nudge's x, y, z in the world
  float arrow_length = 1.f;                          // metres; the ring's radius is kRingScale times it
};
constexpr float kGizmoRingScale = 1.3f;
// The arrow length as a share of the view's half height, whatever the zoom.
constexpr float kGizmoScreenShare = 0.2f;

// A window of `width` x `height` pixels seen through `view_projection` (camera.viewProjection).
struct GizmoScreen {
  Eigen::Matrix4f view_projection = Eigen::Matrix4f::Identity();
  int width = 1, height = 1;
};

// The frame at `centre` with `axes`, sized for the camera (kGizmoScreenShare of the half height).
GizmoFrame makeGizmoFrame(const Eigen::Vector3f& centre, const Eigen::Matrix3f& axes, const OrbitCamera& camera);

// Window pixel of a world point (false: behind the eye).
bool projectToPixel(const GizmoScreen& screen, const Eigen::Vector3f& world, Eigen::Vector2f& pixel);

// The part within `tolerance` pixels of `mouse`, the nearest if several; None if none. An arrow
// that points (nearly) at the eye is no target: along it a drag would not tell a distance.
GizmoPart hitGizmo(const GizmoFrame& frame, const GizmoScreen& screen, const Eigen::Vector2f& mouse, float tolerance = 8.f);

// A drag of one part, from the press to the release. Offsets are measured from the press (not
// summed frame by frame), so the grabbed point stays under the cursor and nothing drifts.
struct GizmoDrag {
  GizmoPart part = GizmoPart::None;
  GizmoFrame frame;                     // at the press (the handle moves with the source)
  std::array<float, 4> start_nudge{};   // x, y, z (m), yaw (deg) at the press
  float start_along = 0.f;              // arrows: the grabbed point's position on the axis (m)
  float start_angle = 0.f;              // ring, facing the eye: the grabbed angle in its plane (rad)
  bool ring_edge_on = false;            // ring seen edge-on: turned by the drag along its tangent
  Eigen::Vector2f start_mouse = Eigen::Vector2f::Zero();
  Eigen::Vector2f tangent_px = Eigen::Vector2f::Zero();  // edge-on ring: pixels per radian at the grab
};

GizmoDrag beginGizmoDrag(GizmoPart part, const GizmoFrame& frame, const GizmoScreen& screen, const Eigen::Vector2f& mouse,
                         const std::array<float, 4>& nudge);
// The nudge with the drag to `mouse`: an arrow changes its own component only, the ring the yaw
// only (wrapped to [-180, 180]); translations kept within +-20 m as the panel's fields are.
std::array<float, 4> dragGizmo(const GizmoDrag& drag, const GizmoScreen& screen, const Eigen::Vector2f& mouse);

// The handle as on-top line layers, in drawing order: the dark outline of every line, the lines
// (shafts and heads, ring), `highlighted`'s lines in kHighlight and wider, the tip and pivot
// markers. Keys from `key_base` on (four of them), all with `revision`.
std::vector<LineLayer> gizmoLayers(const GizmoFrame& frame, GizmoPart highlighted, std::uint64_t key_base,
                                   std::uint64_t revision);

}  // namespace mapstation::gui
