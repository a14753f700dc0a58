#include "mapstation/gui/camera.hpp"

#include <algorithm>
#include <cmath>

namespace mapstation::gui {
namespace {
constexpr float kMaxPitch = 1.5702f;  // just short of straight down, where "up" is undefined
}

Eigen::Vector3f OrbitCamera::eye() const {
  const Eigen::Vector3f dir(std::cos(pitch) * std::cos(yaw), std::cos(pitch) * std::sin(yaw), std::sin(pitch));
  return target + distance * dir;
}

Eigen::Matrix4f OrbitCamera::view() const {
  const Eigen::Vector3f e = eye();
  const Eigen::Vector3f f = (target - e).normalized();
  // Near the pole use the yaw direction as up, so the top view keeps a stable orientation.
  Eigen::Vector3f up = Eigen::Vector3f::UnitZ();
  if (std::abs(f.dot(up)) > 0.999f) up = Eigen::Vector3f(-std::cos(yaw), -std::sin(yaw), 0.f);
  const Eigen::Vector3f s = f.cross(up).normalized();
  const Eigen::Vector3f u = s.cross(f);
  Eigen::Matrix4f m = Eigen::Matrix4f::Identity();
  m.block<1, 3>(0, 0) = s.transpose();
  m.block<1, 3>(1, 0) = u.transpose();
  m.block<1, 3>(2, 0) = -f.transpose();
  m(0, 3) = -s.dot(e);
  m(1, 3) = -u.dot(e);
  m(2, 3) = f.dot(e);
  return m;
}

Eigen::Matrix4f OrbitCamera::projection(float aspect) const {
  const float near_plane = std::max(0.01f, distance * 0.01f);
  const float far_plane = distance * 20.f + 1000.f;
  Eigen::Matrix4f p = Eigen::Matrix4f::Zero();
  if (orthographic) {
    const float half_h = distance * std::tan(fov_y * 0.5f);
    const float half_w = half_h * aspect;
    p(0, 0) = 1.f / half_w;
    p(1, 1) = 1.f / half_h;
    p(2, 2) = -2.f / (far_plane - near_plane);
    p(2, 3) = -(far_plane + near_plane) / (far_plane - near_plane);
    p(3, 3) = 1.f;
  } else {
    const float f = 1.f / std::tan(fov_y * 0.5f);
    p(0, 0) = f / aspect;
    p(1, 1) = f;
    p(2, 2) = (far_plane + near_plane) / (near_plane - far_plane);
    p(2, 3) = 2.f * far_plane * near_plane / (near_plane - far_plane);
    p(3, 2) = -1.f;
  }
  return p;
}

Eigen::Matrix4f OrbitCamera::viewProjection(int width, int height) const {
  const float aspect = height > 0 ? static_cast<float>(width) / static_cast<float>(height) : 1.f;
  return projection(aspect) * view();
}

void OrbitCamera::orbit(float dx, float dy) {
  yaw -= dx * 0.008f;
  pitch = std::clamp(pitch + dy * 0.008f, -kMaxPitch, kMaxPitch);
}

float OrbitCamera::metresPerPixel(int viewport_height) const {
  return 2.f * distance * std::tan(fov_y * 0.5f) / static_cast<float>(std::max(1, viewport_height));
}

void OrbitCamera::pan(float dx, float dy, int viewport_height) {
  const float metres_per_pixel = 2.f * distance * std::tan(fov_y * 0.5f) / std::max(1, viewport_height);
  const Eigen::Matrix4f v = view();
  const Eigen::Vector3f right = v.block<1, 3>(0, 0).transpose();
  const Eigen::Vector3f up = v.block<1, 3>(1, 0).transpose();
  target += (-dx * right + dy * up) * metres_per_pixel;
}

void OrbitCamera::zoom(float steps) { distance = std::clamp(distance * std::pow(0.85f, steps), 0.05f, 1e5f); }

void OrbitCamera::zoomAt(float steps, float px, float py, int width, int height) {
  // The point under the pixel is target + (ox right - oy up) * metres per pixel; keeping it there
  // while the scale changes moves the target by the offset times the change of scale.
  const float before = metresPerPixel(height);
  zoom(steps);
  const float after = metresPerPixel(height);
  const float ox = px - 0.5f * static_cast<float>(width), oy = py - 0.5f * static_cast<float>(height);
  const Eigen::Matrix4f v = view();
  const Eigen::Vector3f right = v.block<1, 3>(0, 0).transpose();
  const Eigen::Vector3f up = v.block<1, 3>(1, 0).transpose();
  target += (ox * right - oy * up) * (before - after);
}

void OrbitCamera::topView() {
  pitch = kMaxPitch;
  yaw = -1.5707963f;  // eye on the -y side, so +y points up on the screen
  orthographic = true;
}

void OrbitCamera::frame(const Eigen::AlignedBox3f& box, float aspect) {
  if (box.isEmpty()) return;
  target = box.center();
  const Eigen::Vector3f size = box.sizes();
  // Fit the horizontal extent seen from above (the usual case) and the full diagonal otherwise.
  const float half_h = orthographic ? 0.5f * std::max(size.y(), size.x() / std::max(aspect, 1e-3f))
                                    : 0.5f * size.norm();
  distance = std::max(0.5f, 1.08f * half_h / std::tan(fov_y * 0.5f));
}

void OrbitCamera::fitPerspective(const Eigen::AlignedBox3f& box, int width, int height, const Viewport& viewport, float margin) {
  if (box.isEmpty()) return;
  const float w = static_cast<float>(std::max(1, width)), h = static_cast<float>(std::max(1, height));
  // The camera's axes (the orientation does not depend on where the eye is).
  const Eigen::Matrix4f v = view();
  const Eigen::Vector3f right = v.block<1, 3>(0, 0).transpose(), up = v.block<1, 3>(1, 0).transpose();
  const Eigen::Vector3f forward = -v.block<1, 3>(2, 0).transpose();
  // The viewport's edges as slopes x / depth and y / depth of rays from the eye.
  const float x0 = std::clamp(viewport.x0 + margin, 0.f, w), x1 = std::clamp(viewport.x1 - margin, 0.f, w);
  const float y0 = std::clamp(viewport.y0 + margin, 0.f, h), y1 = std::clamp(viewport.y1 - margin, 0.f, h);
  if (x1 - x0 < 1.f || y1 - y0 < 1.f) return;
  const float t = std::tan(fov_y * 0.5f), aspect = w / h;
  const float left = (2.f * x0 / w - 1.f) * t * aspect, rightmost = (2.f * x1 / w - 1.f) * t * aspect;
  const float bottom = (1.f - 2.f * y1 / h) * t, top = (1.f - 2.f * y0 / h) * t;
  // With the eye at a right + b up + c forward, a corner p lies inside when
  //   left (d - c) <= x - a <= rightmost (d - c), and the same for y, b, bottom and top,
  // where x, y, d are p's coordinates on the axes. Each pair of edges touching the box gives c
  // (and a); the farther of the two fits both, the other pair is centred in its slack.
  float l_min = INFINITY, r_max = -INFINITY, b_min = INFINITY, t_max = -INFINITY;
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3f p = box.corner(static_cast<Eigen::AlignedBox3f::CornerType>(i));
    const float x = right.dot(p), y = up.dot(p), d = forward.dot(p);
    l_min = std::min(l_min, x - left * d);
    r_max = std::max(r_max, x - rightmost * d);
    b_min = std::min(b_min, y - bottom * d);
    t_max = std::max(t_max, y - top * d);
  }
  const float c = std::min((l_min - r_max) / (rightmost - left), (b_min - t_max) / (top - bottom));
  const float a = 0.5f * ((r_max + rightmost * c) + (l_min + left * c));
  const float b = 0.5f * ((t_max + top * c) + (b_min + bottom * c));
  const Eigen::Vector3f eye_at = a * right + b * up + c * forward;
  distance = std::max(0.5f, forward.dot(box.center()) - c);
  target = eye_at + distance * forward;
}

}  // namespace mapstation::gui
