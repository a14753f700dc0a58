// Frame times of the renderer on llvmpipe (OSMesa) at 1280x720 for maps of 150k, 1M and 10M
// points, drawn in full and under the GUI's per-frame point budget.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "mapstation/gui/camera.hpp"
#include "mapstation/gui/gl_context.hpp"
#include "mapstation/gui/renderer.hpp"
#include "mapstation/gui/scene.hpp"

using namespace mapstation::gui;

namespace {

// A garage-like map: `total` points in scans of 24k (the Avia scan size), spread over 40 x 30 m.
Scene makeScene(std::size_t total) {
  Scene scene;
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> ux(-20.f, 20.f), uy(-15.f, 15.f), uz(0.f, 3.f), ui(0.f, 100.f);
  const std::size_t per_scan = 24000;
  for (std::size_t done = 0, key = 0; done < total; done += per_scan, ++key) {
    auto pts = std::make_shared<DisplayPoints>();
    const std::size_t n = std::min(per_scan, total - done);
    pts->reserve(n);
    for (std::size_t i = 0; i < n; ++i) pts->emplace_back(ux(rng), uy(rng), uz(rng), ui(rng));
    PointLayer layer;
    layer.key = key;
    layer.points = pts;
    layer.point_size = 2.f;
    scene.points.push_back(std::move(layer));
  }
  return scene;
}

double msSince(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
}

}  // namespace

int main(int argc, char** argv) {
  const int width = 1280, height = 720;
  const std::vector<std::size_t> budgets = {0, 1500000, 300000, 150000};  // 0: every point; 150k is the GUI default
  const std::vector<std::size_t> sizes = {150000, 1000000, 10000000};
  auto context = makeOsMesaContext(width, height);
  Renderer renderer;
  std::printf("renderer=%s\nsize=%dx%d\npoint_size=2\nbudgets=0(all),1500000,300000,150000\n"
              "note=timed while other builds share the 2 cores\n\n",
              context->description().c_str(), width, height);
  std::printf("%-10s %-16s %12s %12s %10s %12s\n", "points", "method", "upload_ms", "frame_ms", "fps", "drawn");
  for (const std::size_t n : sizes) {
    Scene scene = makeScene(n);
    OrbitCamera camera;
    camera.frame(scene.bounds(), static_cast<float>(width) / height);
    for (const std::size_t budget : budgets) {
      const bool budgeted = budget > 0;
      if (budgeted && budget >= n) continue;  // the same as drawing every point
      scene.point_budget = budget;
      // First frame uploads; then a few orbiting frames (the interactive case), read back each
      // time so the GPU work is really finished.
      auto t0 = std::chrono::steady_clock::now();
      renderer.render(scene, camera, width, height);
      renderer.pick(width / 2, height / 2);
      const double upload = msSince(t0);
      const int frames = n >= 5000000 && !budgeted ? 2 : 6;
      FrameStats stats;
      t0 = std::chrono::steady_clock::now();
      for (int f = 0; f < frames; ++f) {
        camera.orbit(5.f, 0.f);
        stats = renderer.render(scene, camera, width, height);
        renderer.pick(width / 2, height / 2);  // waits for the frame (glReadPixels)
      }
      const double frame = msSince(t0) / frames;
      std::printf("%-10zu %-16s %12.1f %12.1f %10.1f %12zu\n", n, budgeted ? ("budget " + std::to_string(budget / 1000) + "k").c_str() : "all points", upload, frame,
                  1000.0 / frame, stats.points_drawn);
    }
  }
  return 0;
}
