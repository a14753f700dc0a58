#pragma once
// An orbit camera around a target in a z-up world: yaw about z, pitch above the horizon,
// distance; perspective or orthographic (the top view of grids and plans).
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace mapstation::gui {

// A rectangle of the window in pixels, top-left origin: the part a view is seen through.
struct Viewport {
  float x0 = 0.f, y0 = 0.f, x1 = 0.f, y1 = 0.f;
  float width() const { return x1 - x0; }
  float height() const { return y1 - y0; }
};

struct OrbitCamera {
  Eigen::Vector3f target = Eigen::Vector3f::Zero();
  float yaw = -2.2f;     // radians, direction from the target to the eye, about +z
  float pitch = 0.6f;    // radians above the horizon, in (-pi/2, pi/2)
  float distance = 30.f; // metres from the target (also sets the orthographic scale)
  float fov_y = 0.87f;   // radians (50 degrees)
  bool orthographic = false;

  Eigen::Vector3f eye() const;
  Eigen::Matrix4f view() const;
  Eigen::Matrix4f projection(float aspect) const;
  Eigen::Matrix4f viewProjection(int width, int height) const;

  // Mouse deltas in pixels.
  void orbit(float dx_pixels, float dy_pixels);
  void pan(float dx_pixels, float dy_pixels, int viewport_height);
  void zoom(float wheel_steps);  // > 0 closer
  // Zooms about the window pixel (px, py) (top-left origin) instead of the centre: the point under
  // it on the target's plane stays under it.
  void zoomAt(float wheel_steps, float px, float py, int width, int height);
  // Metres one pixel spans on the target's plane (also the orthographic scale).
  float metresPerPixel(int viewport_height) const;
  // Straight down, orthographic; north (+y) up on the screen.
  void topView();
  // Centres the box and backs off until it fits the viewport.
  void frame(const Eigen::AlignedBox3f& box, float aspect);
  // Perspective (#18): keeps the orientation and moves the eye until the box's 8 corners project
  // inside `viewport` (window pixels, of a projection spanning width x height), `margin` pixels
  // in from its edges, as close as that allows; the target becomes the box centre's depth.
  void fitPerspective(const Eigen::AlignedBox3f& box, int width, int height, const Viewport& viewport, float margin);
};

}  // namespace mapstation::gui
