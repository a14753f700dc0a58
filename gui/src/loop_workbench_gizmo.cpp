// The loop workbench's move / rotate handle: geometry, hit testing and drag math (see the header).
#include "mapstation/gui/loop_workbench_gizmo.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>

namespace mapstation::gui {
namespace {

constexpr float kPi = static_cast<float>(M_PI);
constexpr int kRingSamples = 72;
// An arrow shorter than this on the screen points at the eye: not a target (nor dragged).
constexpr float kMinArrowPixels = 12.f;
// Below this |cos| between the mouse ray and the ring's axis the ring is seen edge-on: the ray
// meets its plane far away, so the angle would jump; the drag then follows the ring's tangent.
constexpr float kEdgeOnCos = 0.25f;

struct Ray {
  Eigen::Vector3f origin, direction;  // direction normalised
};

// The world ray under a window pixel (from the near plane to the far plane).
Ray rayAt(const GizmoScreen& s, const Eigen::Vector2f& px) {
  const float x = 2.f * px.x() / static_cast<float>(std::max(1, s.width)) - 1.f;
  const float y = 1.f - 2.f * px.y() / static_cast<float>(std::max(1, s.height));
  const Eigen::Matrix4f inv = s.view_projection.inverse();
  const Eigen::Vector4f n = inv * Eigen::Vector4f(x, y, -1.f, 1.f);
  const Eigen::Vector4f f = inv * Eigen::Vector4f(x, y, 1.f, 1.f);
  const Eigen::Vector3f a = n.head<3>() / n.w(), b = f.head<3>() / f.w();
  return {a, (b - a).normalized()};
}

Eigen::Vector3f ringPoint(const GizmoFrame& f, float angle) {
  const float r = kGizmoRingScale * f.arrow_length;
  return f.centre + r * (std::cos(angle) * f.axes.col(0) + std::sin(angle) * f.axes.col(1));
}

float distanceToSegment(const Eigen::Vector2f& p, const Eigen::Vector2f& a, const Eigen::Vector2f& b) {
  const Eigen::Vector2f ab = b - a;
  const float len2 = ab.squaredNorm();
  const float t = len2 > 0.f ? std::clamp((p - a).dot(ab) / len2, 0.f, 1.f) : 0.f;
  return (a + t * ab - p).norm();
}

// The position (m from the centre) of the point of axis `i` nearest the ray: the point under the cursor.
bool alongAxis(const GizmoFrame& f, int i, const Ray& ray, float& t) {
  const Eigen::Vector3f u = f.axes.col(i).normalized(), v = ray.direction;
  const Eigen::Vector3f w0 = f.centre - ray.origin;
  const float b = u.dot(v), d = u.dot(w0), e = v.dot(w0);
  const float denom = 1.f - b * b;  // u and v are unit vectors
  if (denom < 1e-6f) return false;  // the axis runs along the ray
  t = (b * e - d) / denom;
  return std::isfinite(t);
}

// The angle in the ring's plane of the point where the ray meets it.
bool angleOnRing(const GizmoFrame& f, const Ray& ray, float& angle) {
  const Eigen::Vector3f n = f.axes.col(2).normalized();
  const float dn = n.dot(ray.direction);
  if (std::abs(dn) < 1e-6f) return false;
  const Eigen::Vector3f p = ray.origin + (n.dot(f.centre - ray.origin) / dn) * ray.direction;
  const Eigen::Vector3f local = f.axes.transpose() * (p - f.centre);
  angle = std::atan2(local.y(), local.x());
  return std::isfinite(angle);
}

float wrapDegrees(float deg) {
  deg = std::fmod(deg + 180.f, 360.f);
  if (deg < 0.f) deg += 360.f;
  return deg - 180.f;
}

Rgba partColor(GizmoPart part) {
  switch (part) {
    case GizmoPart::AxisX: return gizmo_color::kAxisX;
    case GizmoPart::AxisY: return gizmo_color::kAxisY;
    case GizmoPart::AxisZ: return gizmo_color::kAxisZ;
    default: return gizmo_color::kYawRing;
  }
}

GizmoPart axisPart(int i) { return static_cast<GizmoPart>(static_cast<int>(GizmoPart::AxisX) + i); }

}  // namespace

const char* gizmoPartName(GizmoPart part) {
  switch (part) {
    case GizmoPart::AxisX: return "x";
    case GizmoPart::AxisY: return "y";
    case GizmoPart::AxisZ: return "z";
    case GizmoPart::YawRing: return "yaw";
    default: return "none";
  }
}

GizmoFrame makeGizmoFrame(const Eigen::Vector3f& centre, const Eigen::Matrix3f& axes, const OrbitCamera& camera) {
  GizmoFrame f;
  f.centre = centre;
  f.axes = axes;
  // Half the view's height at the centre's depth (the orthographic view: the same everywhere).
  float depth = camera.distance;
  if (!camera.orthographic) {
    const Eigen::Vector3f eye = camera.eye();
    const Eigen::Vector3f forward = (camera.target - eye).normalized();
    depth = std::max(0.05f * camera.distance, (centre - eye).dot(forward));
  }
  f.arrow_length = kGizmoScreenShare * depth * std::tan(0.5f * camera.fov_y);
  return f;
}

bool projectToPixel(const GizmoScreen& s, const Eigen::Vector3f& world, Eigen::Vector2f& pixel) {
  const Eigen::Vector4f clip = s.view_projection * world.homogeneous();
  if (clip.w() <= 1e-9f) return false;
  pixel = Eigen::Vector2f((clip.x() / clip.w() + 1.f) * 0.5f * static_cast<float>(s.width),
                          (1.f - clip.y() / clip.w()) * 0.5f * static_cast<float>(s.height));
  return std::isfinite(pixel.x()) && std::isfinite(pixel.y());
}

GizmoPart hitGizmo(const GizmoFrame& f, const GizmoScreen& s, const Eigen::Vector2f& mouse, float tolerance) {
  GizmoPart best = GizmoPart::None;
  float best_d = tolerance;
  Eigen::Vector2f c;
  if (!projectToPixel(s, f.centre, c)) return best;
  for (int i = 0; i < 3; ++i) {
    Eigen::Vector2f tip;
    if (!projectToPixel(s, f.centre + f.arrow_length * f.axes.col(i), tip) || (tip - c).norm() < kMinArrowPixels) continue;
    const float d = distanceToSegment(mouse, c, tip);
    if (d <= best_d) best_d = d, best = axisPart(i);
  }
  Eigen::Vector2f prev;
  bool has_prev = projectToPixel(s, ringPoint(f, 0.f), prev);
  for (int k = 1; k <= kRingSamples; ++k) {
    Eigen::Vector2f p;
    const bool ok = projectToPixel(s, ringPoint(f, 2.f * kPi * static_cast<float>(k) / kRingSamples), p);
    if (ok && has_prev) {
      const float d = distanceToSegment(mouse, prev, p);
      if (d < best_d) best_d = d, best = GizmoPart::YawRing;  // strictly nearer: an arrow keeps a tie
    }
    prev = p;
    has_prev = ok;
  }
  return best;
}

GizmoDrag beginGizmoDrag(GizmoPart part, const GizmoFrame& f, const GizmoScreen& s, const Eigen::Vector2f& mouse,
                         const std::array<float, 4>& nudge) {
  GizmoDrag drag;
  drag.part = part;
  drag.frame = f;
  drag.start_nudge = nudge;
  drag.start_mouse = mouse;
  const Ray ray = rayAt(s, mouse);
  if (part == GizmoPart::AxisX || part == GizmoPart::AxisY || part == GizmoPart::AxisZ) {
    const int i = static_cast<int>(part) - static_cast<int>(GizmoPart::AxisX);
    if (!alongAxis(f, i, ray, drag.start_along)) drag.part = GizmoPart::None;
    return drag;
  }
  if (part != GizmoPart::YawRing) return drag;
  drag.ring_edge_on = std::abs(ray.direction.dot(f.axes.col(2).normalized())) < kEdgeOnCos ||
                      !angleOnRing(f, ray, drag.start_angle);
  if (!drag.ring_edge_on) return drag;
  // Edge-on: the ring's sample nearest the cursor (the front one of two that project alike).
  float best_d = std::numeric_limits<float>::infinity(), best_z = best_d, grabbed = 0.f;
  for (int k = 0; k < kRingSamples; ++k) {
    const float a = 2.f * kPi * static_cast<float>(k) / kRingSamples;
    Eigen::Vector2f p;
    if (!projectToPixel(s, ringPoint(f, a), p)) continue;
    const Eigen::Vector4f clip = s.view_projection * ringPoint(f, a).homogeneous();
    const float d = (p - mouse).norm(), z = clip.z() / clip.w();
    if (d < best_d - 2.f || (d < best_d + 2.f && z < best_z)) {
      best_d = std::min(best_d, d);
      best_z = z;
      grabbed = a;
    }
  }
  const float eps = 0.01f;
  Eigen::Vector2f p0, p1;
  if (projectToPixel(s, ringPoint(f, grabbed - eps), p0) && projectToPixel(s, ringPoint(f, grabbed + eps), p1)) {
    drag.tangent_px = (p1 - p0) / (2.f * eps);
  }
  return drag;
}

std::array<float, 4> dragGizmo(const GizmoDrag& drag, const GizmoScreen& s, const Eigen::Vector2f& mouse) {
  std::array<float, 4> nudge = drag.start_nudge;
  const Ray ray = rayAt(s, mouse);
  if (drag.part == GizmoPart::AxisX || drag.part == GizmoPart::AxisY || drag.part == GizmoPart::AxisZ) {
    const int i = static_cast<int>(drag.part) - static_cast<int>(GizmoPart::AxisX);
    float t = drag.start_along;
    if (alongAxis(drag.frame, i, ray, t)) nudge[i] = std::clamp(drag.start_nudge[i] + (t - drag.start_along), -20.f, 20.f);
    return nudge;
  }
  if (drag.part != GizmoPart::YawRing) return nudge;
  float turned = 0.f;  // radians, about the ring's axis
  if (!drag.ring_edge_on) {
    float angle = drag.start_angle;
    if (!angleOnRing(drag.frame, ray, angle)) return nudge;
    turned = angle - drag.start_angle;
  } else if (drag.tangent_px.squaredNorm() > 1.f) {
    turned = (mouse - drag.start_mouse).dot(drag.tangent_px) / drag.tangent_px.squaredNorm();
  } else {
    turned = (mouse.x() - drag.start_mouse.x()) * (0.5f * kPi / 180.f);  // no tangent to follow: half a degree a pixel
  }
  nudge[3] = wrapDegrees(drag.start_nudge[3] + turned * 180.f / kPi);
  return nudge;
}

std::vector<LineLayer> gizmoLayers(const GizmoFrame& f, GizmoPart highlighted, std::uint64_t key_base, std::uint64_t revision) {
  LineLayer outline, normal, lit, markers;
  outline.key = key_base + 3;
  normal.key = key_base;
  lit.key = key_base + 1;
  markers.key = key_base + 2;
  for (LineLayer* l : {&outline, &normal, &lit, &markers}) {
    l->revision = revision;
    l->on_top = true;
  }
  outline.width = 7.f;
  normal.width = 3.f;
  lit.width = 5.f;
  markers.primitive = Primitive::Points;
  markers.width = 10.f;
  auto segment = [&](GizmoPart part, const Eigen::Vector3f& a, const Eigen::Vector3f& b) {
    const bool is_lit = part == highlighted;
    const Rgba color = is_lit ? gizmo_color::kHighlight : partColor(part);
    LineLayer& l = is_lit ? lit : normal;
    l.vertices.push_back({a, color, 0});
    l.vertices.push_back({b, color, 0});
    outline.vertices.push_back({a, gizmo_color::kOutline, 0});
    outline.vertices.push_back({b, gizmo_color::kOutline, 0});
  };
  const float L = f.arrow_length, head = 0.22f * L, head_radius = 0.07f * L;
  for (int i = 0; i < 3; ++i) {
    const GizmoPart part = axisPart(i);
    const Eigen::Vector3f axis = f.axes.col(i), side1 = f.axes.col((i + 1) % 3), side2 = f.axes.col((i + 2) % 3);
    const Eigen::Vector3f tip = f.centre + L * axis, base = f.centre + (L - head) * axis;
    segment(part, f.centre, tip);
    // The head: a cone of six lines from the tip to a circle round the shaft, and the circle.
    Eigen::Vector3f prev = base + head_radius * side1;
    for (int k = 1; k <= 6; ++k) {
      const float a = 2.f * kPi * static_cast<float>(k) / 6.f;
      const Eigen::Vector3f p = base + head_radius * (std::cos(a) * side1 + std::sin(a) * side2);
      segment(part, tip, p);
      segment(part, prev, p);
      prev = p;
    }
    markers.vertices.push_back({tip, part == highlighted ? gizmo_color::kHighlight : partColor(part), 0});
  }
  for (int k = 0; k < kRingSamples; ++k) {
    segment(GizmoPart::YawRing, ringPoint(f, 2.f * kPi * static_cast<float>(k) / kRingSamples),
            ringPoint(f, 2.f * kPi * static_cast<float>(k + 1) / kRingSamples));
  }
  markers.vertices.push_back({f.centre, Rgba{240, 240, 240, 255}, 0});  // the pivot
  return {std::move(outline), std::move(normal), std::move(lit), std::move(markers)};
}

}  // namespace mapstation::gui
