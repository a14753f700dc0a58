// What a Measure click costs on the CPU (pickDrawnPoint: every drawn point projected once), for
// garage-like maps of 150k, 1M and 10M points, drawn under the GUI's default point budget (150k)
// and in full, at 1280x900 from the top and in orbit. The click's visible change (the markers)
// then costs one frame on top. Prints a table; no GL needed.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <random>
#include <vector>

#include "mapstation/gui/camera.hpp"
#include "mapstation/gui/point_pick.hpp"
#include "mapstation/gui/scene.hpp"

using namespace mapstation::gui;

namespace {

// `total` points in scans of 24k (the Avia scan size), over 40 x 30 m, 0-3 m high.
Scene makeScene(std::size_t total) {
  Scene scene;
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> ux(-20.f, 20.f), uy(-15.f, 15.f), uz(0.f, 3.f);
  const std::size_t per_scan = 24000;
  for (std::size_t done = 0, key = 0; done < total; done += per_scan, ++key) {
    auto pts = std::make_shared<DisplayPoints>();
    const std::size_t n = std::min(per_scan, total - done);
    pts->reserve(n);
    for (std::size_t i = 0; i < n; ++i) pts->emplace_back(ux(rng), uy(rng), uz(rng), 0.f);
    PointLayer layer;
    layer.key = key;
    layer.points = std::move(pts);
    scene.points.push_back(std::move(layer));
  }
  return scene;
}

}  // namespace

int main() {
  const int width = 1280, height = 900, clicks = 15;
  std::printf("| map points | budget | view | drawn points | median ms / click | max ms | picked |\n");
  std::printf("|---|---|---|---|---|---|---|\n");
  for (const std::size_t total : {std::size_t{150000}, std::size_t{1000000}, std::size_t{10000000}}) {
    const Scene scene = makeScene(total);
    for (const std::size_t budget : {std::size_t{150000}, std::size_t{0}}) {
      for (const bool top : {true, false}) {
        OrbitCamera camera;
        camera.distance = 45.f;
        if (top) camera.topView();
        const DrawnPoints drawn = drawnPointsOf(scene, camera, width, height, budget);
        std::size_t drawn_points = 0;
        for (const auto& l : drawn.layers) drawn_points += drawnPrefix(l.points->size(), budget, drawn.totalPoints());
        std::mt19937 rng(3);
        std::uniform_real_distribution<float> ux(400.f, 1200.f), uy(100.f, 700.f);
        std::vector<double> ms;
        int picked = 0;
        for (int c = 0; c < clicks; ++c) {
          const Eigen::Vector2f cursor(ux(rng), uy(rng));
          const auto t0 = std::chrono::steady_clock::now();
          picked += pickDrawnPoint(drawn, cursor).has_value();
          ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
        }
        std::sort(ms.begin(), ms.end());
        std::printf("| %zu | %s | %s | %zu | %.1f | %.1f | %d of %d |\n", total, budget ? "150k" : "full", top ? "top" : "orbit",
                    drawn_points, ms[ms.size() / 2], ms.back(), picked, clicks);
      }
    }
  }
  return 0;
}
