#pragma once
// `mapstation --screenshot`: the session drawn by the same renderer into an OSMesa buffer, at
// full resolution (every point), written as a PNG. No display needed.
#include <filesystem>
#include <stdexcept>
#include <string>

#include "mapstation/gui/camera.hpp"
#include "mapstation/gui/scene.hpp"
#include "mapstation/gui/session_scene.hpp"
#include "mapstation/pipeline/progress.hpp"
#include "mapstation/session/session.hpp"

namespace mapstation::gui {

struct ScreenshotOptions {
  View view = View::Map;
  int width = 1600, height = 900;
  PointColoring coloring = PointColoring::Height;
  // 0 draws every point (the default: a screenshot is not interactive). A positive edge
  // voxel-downsamples the display copies first.
  double voxel_size = 0.0;
  float point_size = 1.0f;
  std::string validate() const;  // "" when valid, else naming the field
};

struct ScreenshotResult {
  std::size_t points_drawn = 0;
  std::string gl;  // the OSMesa context's description
  double seconds = 0.0;
  std::vector<std::string> warnings;  // scans that could not be read
  std::string note;  // the empty-state note drawn over the view ("" when the view had its content)
  std::string legend;  // the legend drawn in the corner, as text (Legend::text(); "" when none) (#18)
  std::string summary() const;
};

// The view's part cannot be read (a grid map or plan the session names but that is unreadable);
// the message says why. A view with nothing of its kind yet is drawn with a note instead.
class EmptyViewError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Throws EmptyViewError, GlContextError, io::IoError (the PNG or a session file),
// std::invalid_argument for bad options.
ScreenshotResult writeSessionScreenshot(const session::Session& session, const std::filesystem::path& png,
                                        const ScreenshotOptions& options, pipeline::Progress& progress);

// The camera a view starts with: the map at an angle, the others from the top, framed on `scene`
// in the whole window or in `viewport` (the part of the window the panels leave free).
OrbitCamera defaultCamera(View view, const Scene& scene, int width, int height);
OrbitCamera defaultCamera(View view, const Scene& scene, int width, int height, const Viewport& viewport);
// Keeps the camera's orientation and projection; centres the scene in `viewport` and backs off
// until it fits there (`distance_scale` times the fit).
void frameCamera(OrbitCamera& camera, const Scene& scene, int width, int height, const Viewport& viewport,
                 float distance_scale = 1.f);
// The same for a box (an empty one frames 20 x 20 m about the origin).
void frameCamera(OrbitCamera& camera, Eigen::AlignedBox3f box, int width, int height, const Viewport& viewport,
                 float distance_scale = 1.f);

}  // namespace mapstation::gui
