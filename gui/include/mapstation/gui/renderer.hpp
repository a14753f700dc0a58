#pragma once
// Draws a Scene with OpenGL 3.3 core into its own framebuffer (RGBA8 colour, R32I pick ids,
// depth), so a window, an OSMesa buffer (--screenshot, tests) and the benchmark share one path.
// Needs a current context (GlContext) for its whole life; GL objects are made on first use.
#include <cstdint>
#include <memory>
#include <vector>

#include "mapstation/gui/camera.hpp"
#include "mapstation/gui/pick_id.hpp"
#include "mapstation/gui/scene.hpp"

namespace mapstation::gui {

struct FrameStats {
  std::size_t points_total = 0;  // over every layer
  std::size_t points_drawn = 0;  // after the budget
  std::size_t layers_uploaded = 0;  // GPU uploads this frame (revision changes, new keys)
  bool grid_uploaded = false;       // the grid texture among them
  bool reused = false;  // nothing changed (RenderOptions::reuse_unchanged): the last frame was kept
  std::size_t budget = 0;  // the point budget drawn with (0: every point)
  bool refined = false;    // RenderOptions::refine_step: only points added to the last frame were drawn
  std::size_t points_on_top = 0;  // of points_drawn, in PointLayer::on_top layers (drawn whole)
};

struct RenderOptions {
  // Caps scene.point_budget (0: no cap): the GUI's adaptive budget while the camera moves.
  std::size_t max_points = 0;
  // Render on demand: when the picture's signature (camera, size, budget, every layer's key,
  // revision, data pointer, model and colours, the line vertices themselves, the grid's revision
  // and placement, the scene's colouring, ranges, background and cut) equals the last render's,
  // keep the framebuffer (colour and pick ids) and return the last stats with reused set.
  bool reuse_unchanged = false;
  // Off: only the colour attachment is drawn (the pick ids keep the last frame that wrote them).
  bool write_pick_ids = true;
  // Progressive refinement (0: off): when only the budget grew since the last frame (same
  // signature otherwise), draw at most this many more points on top of the last frame (no clear,
  // no grid, no depth-tested lines), then the on-top lines again over them; the following calls
  // add the next step until the budget is reached. The result equals a full render up to depth
  // ties between layers. A changed picture is always drawn whole.
  std::size_t refine_step = 0;
};

// The point budget while the camera moves: after each moving frame (its render waited for) the
// cap is scaled by target / measured time, bounded to x0.5 .. x1.25 per frame so one slow frame
// (another process on the cores) does not empty the picture at once, never below kMinPoints;
// once the full budget fits the target again the cap is lifted (0).
class MovingBudget {
 public:
  static constexpr std::size_t kMinPoints = 20000;
  std::size_t cap() const { return cap_; }  // RenderOptions::max_points for a moving frame
  // `full`: the points drawn at rest (the scene's budget, at most its points).
  void update(std::size_t points_drawn, double render_ms, double target_ms, std::size_t full);
  void reset() { cap_ = 0; }

 private:
  std::size_t cap_ = 0;
};

class Renderer {
 public:
  // Compiles the embedded shaders; throws std::runtime_error with the compiler log on failure.
  Renderer();
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Renders into the internal framebuffer, resized to width x height. The grid texture is
  // uploaded again only when scene.grid's revision or size changes (its cells are never compared,
  // so a producer must move the revision with every cell change); a new placement only moves the quad.
  FrameStats render(const Scene& scene, const OrbitCamera& camera, int width, int height);
  FrameStats render(const Scene& scene, const OrbitCamera& camera, int width, int height, const RenderOptions& options);
  // Frames really drawn (not reused) since construction.
  std::uint64_t renders() const;
  // The next render draws even when nothing changed (e.g. after drawing into the FBO by other means).
  void invalidate();

  int width() const;
  int height() const;
  // The last frame as RGBA8, top row first (image order). Waits for the GPU.
  std::vector<std::uint8_t> readColor() const;
  // Pick code under pixel (x, y), top-left origin; 0 outside or on the background.
  Pick pick(int x, int y) const;
  // Nearest non-background pick within `radius` pixels (points are small targets).
  Pick pickNear(int x, int y, int radius) const;
  // Copies the colour into the default framebuffer (the window) at 0,0.
  void blitToDefaultFramebuffer(int width, int height) const;
  unsigned colorTexture() const;  // GL name, for ImGui::Image
  std::size_t cachedLayers() const;  // GPU buffers alive (points + lines)
  // Drops every GPU buffer and the grid texture (a new session: its keys and revisions start
  // again at 0 and would match the old session's buffers).
  void clearCaches();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mapstation::gui
