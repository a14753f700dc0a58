#include "mapstation/gui/screenshot.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "mapstation/gui/gl_context.hpp"
#include "mapstation/gui/png_image.hpp"
#include "mapstation/gui/renderer.hpp"
#include "legend.hpp"
#include "window_pixels.hpp"

namespace mapstation::gui {

std::string ScreenshotOptions::validate() const {
  if (width < 16 || height < 16 || width > 16384 || height > 16384) return "size must be between 16x16 and 16384x16384";
  if (!std::isfinite(voxel_size) || voxel_size < 0) return "voxel_size must be >= 0";
  if (!(point_size >= 1.0f && point_size <= 16.0f)) return "point_size must be in [1, 16]";
  return {};
}

std::string ScreenshotResult::summary() const {
  char text[256];
  std::snprintf(text, sizeof text, "%zu points drawn in %.1f s (%s)", points_drawn, seconds, gl.c_str());
  std::string s = note.empty() ? std::string(text) : std::string(text) + "; note shown: " + note;
  return legend.empty() ? s : s + "; legend: " + legend;
}

OrbitCamera defaultCamera(View view, const Scene& scene, int width, int height) {
  return defaultCamera(view, scene, width, height, Viewport{0.f, 0.f, static_cast<float>(width), static_cast<float>(height)});
}

OrbitCamera defaultCamera(View view, const Scene& scene, int width, int height, const Viewport& viewport) {
  OrbitCamera camera;
  if (view != View::Map) camera.topView();
  frameCamera(camera, scene, width, height, viewport);
  return camera;
}

void frameCamera(OrbitCamera& camera, const Scene& scene, int width, int height, const Viewport& viewport,
                 float distance_scale) {
  frameCamera(camera, scene.bounds(), width, height, viewport, distance_scale);
}

void frameCamera(OrbitCamera& camera, Eigen::AlignedBox3f box, int width, int height, const Viewport& viewport,
                 float distance_scale) {
  const float w = static_cast<float>(std::max(1, width)), h = static_cast<float>(std::max(1, height));
  const float vw = std::clamp(viewport.width(), 1.f, w), vh = std::clamp(viewport.height(), 1.f, h);
  if (box.isEmpty()) box = Eigen::AlignedBox3f(Eigen::Vector3f(-10, -10, 0), Eigen::Vector3f(10, 10, 2));
  if (!camera.orthographic) {
    // The box's corners fitted into the viewport (#18: the diagonal fit about the window's centre
    // left part of the map under the panel and the log). A margin for the points' size.
    camera.fitPerspective(box, width, height, viewport, 6.f + 0.02f * std::min(vw, vh));
    if (distance_scale != 1.f) camera.distance *= distance_scale;
    return;
  }
  camera.frame(box, vw / vh);
  // The projection spans the whole window: the fit in vh pixels needs h / vh times the distance.
  camera.distance *= distance_scale * (h / vh);
  // Then the scene's centre (the target) moves to the viewport's centre.
  const float dx = 0.5f * (viewport.x0 + viewport.x1) - 0.5f * w, dy = 0.5f * (viewport.y0 + viewport.y1) - 0.5f * h;
  if (dx != 0.f || dy != 0.f) camera.pan(dx, dy, height);
}

ScreenshotResult writeSessionScreenshot(const session::Session& session, const std::filesystem::path& png,
                                        const ScreenshotOptions& options, pipeline::Progress& progress) {
  const auto start = std::chrono::steady_clock::now();
  const std::string problem = options.validate();
  if (!problem.empty()) throw std::invalid_argument("screenshot: " + problem);
  SessionFiles files;
  files.refresh(session);
  const std::string empty = emptyViewReason(session, files, options.view);
  // A view with nothing of its kind yet (no scans, no grid map, no plan, ...) is drawn with the
  // note the window shows there (#18); a part the session names that cannot be read is an error.
  const bool unreadable = (options.view == View::Grid && !session.grid_map.empty() && !files.grid) ||
                          (options.view == View::Plan && !session.plan.empty() && !files.plan_error.empty());
  if (!empty.empty() && unreadable) {
    throw EmptyViewError("nothing to show in the " + std::string(viewName(options.view)) + " view: " + empty);
  }

  ScreenshotResult result;
  result.note = empty;
  DisplayCloudCache clouds;
  if (options.view != View::Grid && options.view != View::Plan) {
    DisplayCloudOptions cloud_options;
    cloud_options.voxel_size = options.voxel_size;
    pipeline::SubProgress reading(progress, 0.0, 0.8);
    clouds.loadMissing(session, cloud_options, reading);
    result.warnings = clouds.errors();
  }
  SceneOptions scene_options;
  scene_options.view = options.view;
  scene_options.coloring = options.coloring;
  scene_options.point_size = options.point_size;
  const Scene scene = buildScene(session, clouds, files, scene_options);

  progress.report(0.85, "rendering");
  auto context = makeOsMesaContext(options.width, options.height);
  Renderer renderer;
  const OrbitCamera camera = defaultCamera(options.view, scene, options.width, options.height);
  const FrameStats stats = renderer.render(scene, camera, options.width, options.height);
  // The note (empty states) and the colour legend over the view, as in the window (#18).
  const Legend legend = legendFor(scene, options.view);
  result.legend = legend.text();
  const auto pixels = renderWithNote(renderer, options.width, options.height, result.note, &legend);
  progress.report(0.95, "writing " + png.string());
  writePng(png, options.width, options.height, pixels);
  result.points_drawn = stats.points_drawn;
  result.gl = context->description();
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  progress.report(1.0, "done");
  return result;
}

}  // namespace mapstation::gui
