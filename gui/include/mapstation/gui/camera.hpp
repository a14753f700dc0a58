#pragma once
// An orbit camera around a target in a z-up world: yaw about z, pitch above the horizon,
// distance; perspective or orthographic (the top view of grids and plans).
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace mapstation::gui {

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
  // Straight down, orthographic; north (+y) up on the screen.
  void topView();
  // Centres the box and backs off until it fits the viewport.
  void frame(const Eigen::AlignedBox3f& box, float aspect);
};

}  // namespace mapstation::gui
