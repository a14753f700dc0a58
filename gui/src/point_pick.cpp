#include "mapstation/gui/point_pick.hpp"

#include <algorithm>
#include <cmath>

namespace mapstation::gui {

std::size_t DrawnPoints::totalPoints() const {
  std::size_t n = 0;
  // Pick display (#18): on-top layers are drawn whole, outside the budget (renderer.cpp).
  for (const auto& layer : layers) n += layer.points && !layer.on_top ? layer.points->size() : 0;
  return n;
}

DrawnPoints drawnPointsOf(const Scene& scene, const OrbitCamera& camera, int width, int height, std::size_t budget) {
  DrawnPoints drawn;
  drawn.layers = scene.points;
  drawn.budget = budget;
  drawn.clip_above = scene.clip_above;
  drawn.camera = camera;
  drawn.width = width;
  drawn.height = height;
  return drawn;
}

std::size_t drawnPrefix(std::size_t layer_points, std::size_t budget, std::size_t total_points) {
  // As Renderer::render: keep = budget / total when the budget is smaller, the same for every
  // layer, n = ceil(keep * layer points).
  if (budget == 0 || total_points <= budget) return layer_points;
  const double keep = static_cast<double>(budget) / static_cast<double>(total_points);
  return std::min(layer_points, static_cast<std::size_t>(std::ceil(keep * static_cast<double>(layer_points))));
}

std::optional<ScreenPoint> projectToScreen(const OrbitCamera& camera, int width, int height, const Eigen::Vector3f& world) {
  const int w = std::max(1, width), h = std::max(1, height);
  const Eigen::Vector4f clip = camera.viewProjection(w, h) * world.homogeneous();
  if (clip.w() <= 0.f || std::abs(clip.z()) > clip.w()) return std::nullopt;
  ScreenPoint s;
  s.pixel = Eigen::Vector2f((clip.x() / clip.w() + 1.f) * 0.5f * static_cast<float>(w),
                            (1.f - clip.y() / clip.w()) * 0.5f * static_cast<float>(h));
  s.depth = -(camera.view() * world.homogeneous()).z();
  return s;
}

std::optional<PointPick> pickDrawnPoint(const DrawnPoints& drawn, const Eigen::Vector2f& cursor, const PointPickOptions& options) {
  if (drawn.empty()) return std::nullopt;
  const int w = drawn.width, h = drawn.height;
  const Eigen::Matrix4f vp = drawn.camera.viewProjection(w, h);
  const Eigen::Matrix4f view = drawn.camera.view();
  const float r = std::max(0.f, options.radius_px);
  // The pixel the cursor is on, by its centre: what a point sprite covers is decided by centres.
  const Eigen::Vector2f cursor_pixel(std::floor(cursor.x()) + 0.5f, std::floor(cursor.y()) + 0.5f);
  const std::size_t total = drawn.totalPoints();

  std::vector<PointPick> near;  // candidates within the radius
  for (std::size_t li = 0; li < drawn.layers.size(); ++li) {
    const PointLayer& layer = drawn.layers[li];
    if (!layer.points || layer.points->empty()) continue;
    const DisplayPoints& pts = *layer.points;
    const std::size_t n = layer.on_top ? pts.size() : drawnPrefix(pts.size(), drawn.budget, total);  // pick display (#18)
    const Eigen::Matrix4f mvp = vp * layer.model;
    const float half = 0.5f * std::max(1.f, layer.point_size);
    for (std::size_t i = 0; i < n; ++i) {
      const Eigen::Vector4f local(pts[i].x(), pts[i].y(), pts[i].z(), 1.f);
      const Eigen::Vector4f clip = mvp * local;
      if (clip.w() <= 0.f || std::abs(clip.z()) > clip.w()) continue;  // behind, or outside near/far
      const Eigen::Vector2f pixel((clip.x() / clip.w() + 1.f) * 0.5f * static_cast<float>(w),
                                  (1.f - clip.y() / clip.w()) * 0.5f * static_cast<float>(h));
      const float dist = (pixel - cursor).norm();
      if (dist > r && (std::abs(pixel.x() - cursor_pixel.x()) > half || std::abs(pixel.y() - cursor_pixel.y()) > half)) continue;
      const Eigen::Vector4f world = layer.model * local;
      if (world.z() > drawn.clip_above) continue;  // cut away by the ceiling: not drawn
      PointPick p;
      p.layer = li;
      p.layer_key = layer.key;
      p.pick_id = layer.pick_id;
      p.index = i;
      p.local = local.head<3>();
      p.world = world.head<3>();
      p.pixel = pixel;
      p.pixel_distance = dist;
      p.depth = -(view * world).z();
      p.under_cursor = std::abs(pixel.x() - cursor_pixel.x()) <= half && std::abs(pixel.y() - cursor_pixel.y()) <= half;
      near.push_back(p);
    }
  }
  if (near.empty()) return std::nullopt;

  // 1. What the cursor's pixel shows: the frontmost point whose square covers it.
  const PointPick* best = nullptr;
  for (const auto& p : near) {
    if (p.under_cursor && (!best || p.depth < best->depth)) best = &p;
  }
  if (best) return *best;
  // 2. Between points: the nearest on the screen on the frontmost surface within the radius.
  float front = near.front().depth;
  for (const auto& p : near) front = std::min(front, p.depth);
  for (const auto& p : near) {
    if (p.pixel_distance > r || p.depth > front + options.depth_band_m) continue;
    if (!best || p.pixel_distance < best->pixel_distance ||
        (p.pixel_distance == best->pixel_distance && p.depth < best->depth)) {
      best = &p;
    }
  }
  if (!best) return std::nullopt;
  return *best;
}

}  // namespace mapstation::gui
