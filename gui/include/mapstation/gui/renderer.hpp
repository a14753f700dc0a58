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
};

class Renderer {
 public:
  // Compiles the embedded shaders; throws std::runtime_error with the compiler log on failure.
  Renderer();
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Renders into the internal framebuffer, resized to width x height.
  FrameStats render(const Scene& scene, const OrbitCamera& camera, int width, int height);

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

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mapstation::gui
