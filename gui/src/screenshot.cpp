#include "mapstation/gui/screenshot.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>

#include "mapstation/gui/gl_context.hpp"
#include "mapstation/gui/png_image.hpp"
#include "mapstation/gui/renderer.hpp"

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
  return text;
}

OrbitCamera defaultCamera(View view, const Scene& scene, int width, int height) {
  OrbitCamera camera;
  const float aspect = height > 0 ? static_cast<float>(width) / static_cast<float>(height) : 1.f;
  if (view != View::Map) camera.topView();
  Eigen::AlignedBox3f box = scene.bounds();
  if (box.isEmpty()) box = Eigen::AlignedBox3f(Eigen::Vector3f(-10, -10, 0), Eigen::Vector3f(10, 10, 2));
  camera.frame(box, aspect);
  if (view == View::Map) camera.distance *= 0.6f;  // the diagonal fit leaves a wide margin
  return camera;
}

ScreenshotResult writeSessionScreenshot(const session::Session& session, const std::filesystem::path& png,
                                        const ScreenshotOptions& options, pipeline::Progress& progress) {
  const auto start = std::chrono::steady_clock::now();
  const std::string problem = options.validate();
  if (!problem.empty()) throw std::invalid_argument("screenshot: " + problem);
  SessionFiles files;
  files.refresh(session);
  const std::string empty = emptyViewReason(session, files, options.view);
  if (!empty.empty()) throw EmptyViewError("nothing to show in the " + std::string(viewName(options.view)) + " view: " + empty);

  ScreenshotResult result;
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
  const auto pixels = renderer.readColor();
  progress.report(0.95, "writing " + png.string());
  writePng(png, options.width, options.height, pixels);
  result.points_drawn = stats.points_drawn;
  result.gl = context->description();
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  progress.report(1.0, "done");
  return result;
}

}  // namespace mapstation::gui
