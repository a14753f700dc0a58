#pragma once
// Single-point picking: the map point drawn nearest the cursor, found on the CPU among the points
// the renderer really drew in a frame (the same prefix of each layer the point budget kept, the
// ceiling cut applied), depth-aware. The id buffer only says which layer (scan) a pixel shows;
// this says which point. Pure data work (no GL), so Measure and any later point tool share it.
#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "mapstation/gui/camera.hpp"
#include "mapstation/gui/scene.hpp"

namespace mapstation::gui {

// What one frame drew as far as points go: the point layers (their point data is shared, not
// copied), the budget it was drawn with (FrameStats::budget), the ceiling cut, the camera and the
// framebuffer size. A click refers to the picture on the screen, so it is picked against the
// frame that was drawn, not the scene the next frame would draw.
struct DrawnPoints {
  std::vector<PointLayer> layers;
  std::size_t budget = 0;  // 0: every point
  float clip_above = 1e30f;
  OrbitCamera camera;
  int width = 0, height = 0;  // framebuffer pixels

  bool empty() const { return layers.empty() || width <= 0 || height <= 0; }
  std::size_t totalPoints() const;  // of the layers the budget thins (not PointLayer::on_top)
};

DrawnPoints drawnPointsOf(const Scene& scene, const OrbitCamera& camera, int width, int height, std::size_t budget);

// How many points of a layer of `layer_points` a frame with `budget` over `total_points` draws:
// the renderer draws the same fraction of every layer, rounded up (renderer.cpp).
std::size_t drawnPrefix(std::size_t layer_points, std::size_t budget, std::size_t total_points);

struct PointPickOptions {
  // Points drawn within this many pixels of the cursor are candidates (points are small targets).
  float radius_px = 6.f;
  // Candidates up to this far behind the frontmost one count as the same surface; among those the
  // one nearest the cursor on the screen wins. Farther ones are hidden behind it.
  float depth_band_m = 0.25f;
};

struct PointPick {
  std::size_t layer = 0;       // index into DrawnPoints::layers
  std::uint64_t layer_key = 0; // PointLayer::key (the scan id for session scenes)
  std::int32_t pick_id = 0;    // PointLayer::pick_id (decodePick: the scan)
  std::size_t index = 0;       // into the layer's points
  Eigen::Vector3f local = Eigen::Vector3f::Zero();  // in the layer's frame
  Eigen::Vector3f world = Eigen::Vector3f::Zero();
  Eigen::Vector2f pixel = Eigen::Vector2f::Zero();  // where it was drawn (framebuffer pixels, top-left origin)
  float pixel_distance = 0.f;  // from the cursor
  float depth = 0.f;           // metres in front of the camera, along its axis
  bool under_cursor = false;   // its drawn square covers the cursor (it is what the pixel shows)
};

// Framebuffer pixel (top-left origin) and depth in front of the camera of a world point, as the
// renderer projects it; nullopt behind the camera or outside the near/far range.
struct ScreenPoint {
  Eigen::Vector2f pixel;
  float depth = 0.f;
};
std::optional<ScreenPoint> projectToScreen(const OrbitCamera& camera, int width, int height, const Eigen::Vector3f& world);

// The point the cursor at `cursor` (framebuffer pixels, top-left origin) points at:
// 1. the points whose drawn square (PointLayer::point_size) covers the cursor: the frontmost of
//    them, which is what that pixel shows;
// 2. else the points drawn within radius_px: among those within depth_band_m of the frontmost,
//    the nearest to the cursor (ties: the nearer to the camera).
// nullopt when no drawn point is that close.
std::optional<PointPick> pickDrawnPoint(const DrawnPoints& drawn, const Eigen::Vector2f& cursor,
                                        const PointPickOptions& options = {});

}  // namespace mapstation::gui
