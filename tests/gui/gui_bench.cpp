// Frame times of the renderer on llvmpipe (OSMesa) at 1280x720 for maps of 150k, 1M and 10M
// points, drawn in full and under the GUI's per-frame point budget; then whole GUI frames
// (panels, scene, render) of the headless GuiApp on a session on disk, and the scene building
// with and without the SceneCache. Rows for render on demand (idle, a job running with the camera
// still), the adaptive budget while orbiting (MovingBudget, 35 ms) and the refinement at rest, on
// the synthetic maps (up to 10 M points) and on the GUI; and the pick-id attachment on / off.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <thread>
#include <algorithm>
#include <vector>

#include "mapstation/gui/camera.hpp"
#include "mapstation/gui/gl_context.hpp"
#include "mapstation/gui/gui_app.hpp"
#include "mapstation/io/grid_map_io.hpp"
#include "mapstation/io/point_cloud_io.hpp"
#include "mapstation/gui/renderer.hpp"
#include "mapstation/gui/scene.hpp"

using namespace mapstation::gui;

// gui_bench_response.cpp: input to visible change, idle CPU (window and headless loop).
void benchClickToVisible(GuiApp& app, const OrbitCamera& start);
void benchOrbitBudgets(GuiApp& app, const OrbitCamera& start);
std::string benchIdleWindow(const std::filesystem::path& session, double settle_s, double sample_s);
void benchIdleHeadless(GuiApp& app, double sample_s);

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

// A session on disk like the garage: `scans` scans of 24k points over 40 x 30 m, odometry along
// a loop, odometry edges, and a 40 x 30 m grid at 5 cm (800 x 600 cells).
std::filesystem::path makeBenchSession(int scans) {
  const auto dir = std::filesystem::temp_directory_path() / "mapstation_gui_bench_session";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir / "scans");
  mapstation::session::Session s;
  s.name = "gui bench";
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> ux(-20, 20), uy(-15, 15), uz(0, 3), ui(0, 100);
  for (int i = 0; i < scans; ++i) {
    mapstation::geometry::PointCloud cloud;
    for (int k = 0; k < 24000; ++k) {
      cloud.points.emplace_back(ux(rng), uy(rng), uz(rng));
      cloud.intensity.push_back(static_cast<float>(ui(rng)));
    }
    const std::string file = "scans/scan_" + std::to_string(i) + ".pcd";
    mapstation::io::writePointCloud(dir / file, cloud);
    mapstation::session::Scan scan;
    scan.id = i;
    scan.file = file;
    scan.t_begin = 0.1 * i;
    scan.t_end = scan.t_begin + 0.1;
    mapstation::session::Pose3 pose = mapstation::session::Pose3::Identity();
    pose.translation() = Eigen::Vector3d(0.1 * i, 0.05 * i, 0.5);
    scan.odometry = pose;
    s.scans.push_back(scan);
    if (i > 0) {
      mapstation::session::PoseGraphEdge e;
      e.from = i - 1;
      e.to = i;
      s.edges.push_back(e);
    }
  }
  mapstation::geometry::OccupancyGrid grid(800, 600, 0.05, mapstation::geometry::Occupancy::Free);
  for (std::size_t c = 0; c < grid.cells.size(); c += 7) grid.cells[c] = mapstation::geometry::Occupancy::Occupied;
  grid.origin_x = -20;
  grid.origin_y = -15;
  mapstation::io::writeGridMap(dir / "map.yaml", grid);
  s.grid_map = "map.yaml";
  mapstation::session::saveSession(s, dir);
  return dir;
}

// One row of GUI frames: `frames` frames with `step` before each, timed to the end of each frame's
// GPU work (a pick read waits for it).
struct Row {
  double ms = 0, worst = 0, p90 = 0;
  std::size_t renders = 0, drawn_min = ~std::size_t{0}, drawn_max = 0;
};
template <typename Step>
Row timeFrames(GuiApp& app, int frames, Step step) {
  Row r;
  const std::uint64_t renders0 = app.renderer().renders();
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<double> times;
  for (int f = 0; f < frames; ++f) {
    const auto t = std::chrono::steady_clock::now();
    step(f);
    app.frame();
    (void)app.renderer().pick(640, 360);
    times.push_back(msSince(t));
    r.worst = std::max(r.worst, times.back());
    r.drawn_min = std::min(r.drawn_min, app.lastFrame().points_drawn);
    r.drawn_max = std::max(r.drawn_max, app.lastFrame().points_drawn);
  }
  r.ms = msSince(t0) / frames;
  std::sort(times.begin(), times.end());
  r.p90 = times[std::min(times.size() - 1, static_cast<std::size_t>(0.9 * static_cast<double>(times.size())))];
  r.renders = app.renderer().renders() - renders0;
  return r;
}

void printRow(const char* label, const char* mode, const Row& r, int frames) {
  char drawn[48];
  if (r.drawn_min == r.drawn_max) {
    std::snprintf(drawn, sizeof drawn, "%zu", r.drawn_max);
  } else {
    std::snprintf(drawn, sizeof drawn, "%zu-%zu", r.drawn_min, r.drawn_max);
  }
  std::printf("%-34s %-24s %9.1f %9.1f %9.1f %9.1f %9d/%-3d %16s\n", label, mode, r.ms, r.p90, r.worst, 1000.0 / r.ms,
              static_cast<int>(r.renders), frames, drawn);
}

// Render on demand and the adaptive budget: idle frames, frames while a pipeline job runs (the
// camera still), orbiting with the adaptive budget (and the frame after it rests).
void benchGuiOnDemand(GuiApp& app, const OrbitCamera& start, int scans) {
  app.state().point_budget = 150000;
  char label[64];
  std::snprintf(label, sizeof label, "%d scans, %zu pts", scans, app.lastFrame().points_total);
  std::printf("\n%-34s %-24s %9s %9s %9s %9s %13s %16s\n", "gui frame, budget 150k", "mode", "frame_ms", "p90_ms", "worst_ms", "fps",
              "3D renders", "drawn");
  const int frames = 20;
  auto noop = [](int) {};
  for (const bool on_demand : {false, true}) {
    app.state().render_on_demand = on_demand;
    app.state().adaptive_budget = false;
    app.camera() = start;
    for (int i = 0; i < 4; ++i) app.frame();
    printRow(label, on_demand ? "idle, on demand" : "idle, every frame", timeFrames(app, frames, noop), frames);
  }
  // A job on the worker thread (odometry on the 12 scans) with the camera still: it competes for
  // the two cores, and the panels show its progress every frame.
  for (const bool on_demand : {false, true}) {
    app.state().render_on_demand = on_demand;
    app.camera() = start;
    for (int i = 0; i < 4; ++i) app.frame();
    const std::string why = app.jobs().start("odometry", app.session());
    if (!why.empty()) {
      std::printf("%-34s (no job: %s)\n", label, why.c_str());
      break;
    }
    const Row r = timeFrames(app, frames, noop);
    const bool still = app.jobs().running();
    printRow(label, on_demand ? "job runs, on demand" : "job runs, every frame", r, frames);
    if (!still) std::printf("%-34s (the job ended within the row)\n", "");
    app.jobs().cancel();
    for (int i = 0; i < 2000 && app.jobs().running(); ++i) {
      app.frame();
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    app.frame();
  }
  // Orbiting: every frame moves the camera 5 px.
  app.state().render_on_demand = true;
  for (const bool adaptive : {false, true}) {
    app.state().adaptive_budget = adaptive;
    app.camera() = start;
    for (int i = 0; i < 4; ++i) app.frame();
    if (adaptive) {  // the budget adapts over the first moving frames; time it once it settled
      for (int i = 0; i < 10; ++i) {
        app.camera().orbit(-5.f, 0.f);
        app.frame();
      }
    }
    const Row r = timeFrames(app, frames, [&](int) { app.camera().orbit(5.f, 0.f); });
    char mode[48];
    // "fixed": every orbiting frame at the panel's point budget (150 k by default), not every point.
    if (adaptive) {
      std::snprintf(mode, sizeof mode, "orbit, adaptive %.0f ms", static_cast<double>(app.state().move_target_ms));
    } else {
      std::snprintf(mode, sizeof mode, "orbit, fixed %d k budget", app.state().point_budget / 1000);
    }
    printRow(label, mode, r, frames);
    if (adaptive) {
      std::printf("%-34s   moving budget %zu points, 3D render %.1f ms (glFinish'ed)\n", "", app.movingBudget(),
                  app.lastMovingRenderMs());
      const Row rest = timeFrames(app, 6, noop);  // refining to the full budget, then kept
      printRow(label, "at rest (refines, kept)", rest, 6);
    }
  }
  app.state().adaptive_budget = true;
}

// Whole GUI frames: the headless GuiApp on the bench session in the map view.
void benchGuiFrames(mapstation::gui::GlContext& context) {
  const int scans = 12;
  const auto dir = makeBenchSession(scans);
  GuiApp app(context, GuiPlatform::Headless);
  if (!app.openSession(dir)) {
    std::printf("gui frame: cannot open the bench session\n");
    return;
  }
  for (int i = 0; i < 2000 && (app.cloudLoader().running() || app.clouds().size() < static_cast<std::size_t>(scans)); ++i) {
    app.frame();
  }
  app.frame();
  const OrbitCamera start = app.camera();  // every row orbits from the same framed view
  std::printf("\n%-26s %-18s %10s %10s %12s %8s\n", "gui frame (map view)", "budget", "frame_ms", "fps", "drawn", "uploads");
  // The fixed-budget rows as before the adaptive budget (every orbiting frame at the full budget).
  app.state().adaptive_budget = false;
  for (const int budget : {150000, 100000, 75000, 50000}) {
    app.state().point_budget = budget;
    for (int i = 0; i < 8; ++i) app.frame();  // settle (the budget change rebuilds the scene once)
    app.camera() = start;
    const int frames = 15;
    auto t0 = std::chrono::steady_clock::now();
    for (int f = 0; f < frames; ++f) {
      app.camera().orbit(5.f, 0.f);
      app.frame();
      (void)app.renderer().pick(640, 360);  // waits for the frame
    }
    const double ms = msSince(t0) / frames;
    char label[64];
    std::snprintf(label, sizeof label, "%d scans, %zu pts", scans, app.lastFrame().points_total);
    std::printf("%-26s %-18s %10.1f %10.1f %12zu %8zu\n", label, (std::to_string(budget / 1000) + "k").c_str(), ms, 1000.0 / ms,
                app.lastFrame().points_drawn, app.lastFrame().layers_uploaded);
  }
  benchGuiOnDemand(app, start, scans);
  benchClickToVisible(app, start);
  benchOrbitBudgets(app, start);
  benchIdleHeadless(app, 10.0);
  app.state().adaptive_budget = false;
  app.state().render_on_demand = false;
  // The scene on its own: rebuilt every frame (before the cache) and through the cache.
  SessionFiles files;
  files.refresh(app.session());
  SceneOptions options;
  options.point_budget = 150000;
  {
    // The same frames with the per-frame rebuild the GUI did before the SceneCache.
    app.state().point_budget = 150000;
    for (int i = 0; i < 8; ++i) app.frame();
    app.camera() = start;
    const int frames = 15;
    auto t1 = std::chrono::steady_clock::now();
    std::size_t n = 0;
    for (int f = 0; f < frames; ++f) {
      app.camera().orbit(5.f, 0.f);
      n += buildScene(app.session(), app.clouds(), files, options).lines.size();
      app.frame();
      (void)app.renderer().pick(640, 360);
    }
    const double ms = msSince(t1) / frames;
    std::printf("\n%-26s %-18s %10s %10s %12s\n", "gui frame, scene rebuilt", "budget", "frame_ms", "fps", "drawn");
    std::printf("%-26s %-18s %10.1f %10.1f %12zu\n", "+ buildScene every frame", "150k (as before)", ms, 1000.0 / ms,
                app.lastFrame().points_drawn + 0 * n);
  }
  const int reps = 30;
  auto t0 = std::chrono::steady_clock::now();
  std::size_t layers = 0;
  for (int i = 0; i < reps; ++i) layers += buildScene(app.session(), app.clouds(), files, options).points.size();
  const double uncached = msSince(t0) / reps;
  SceneCache cache;
  cache.update(app.session(), app.clouds(), files, options);
  t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < reps; ++i) layers += cache.update(app.session(), app.clouds(), files, options).points.size();
  const double cached = msSince(t0) / reps;
  std::printf("\n%-40s %10s\n", "scene (map view, 800x600 grid)", "ms");
  std::printf("%-40s %10.2f\n", "buildScene every frame (before)", uncached);
  std::printf("%-40s %10.3f\n", "SceneCache::update, nothing changed", cached);
  std::printf("(%zu layers)\n", layers);

  // Where a frame's GPU time goes (llvmpipe): the same scene rendered whole and without parts.
  const Scene whole = buildScene(app.session(), app.clouds(), files, options);
  Scene no_grid = whole, no_points = whole, empty, at100k = whole, at50k = whole;
  at100k.point_budget = 100000;
  at50k.point_budget = 50000;
  Scene cut = whole;
  cut.clip_above = 1.5f;
  no_grid.grid.reset();
  no_points.points.clear();
  Renderer renderer;
  OrbitCamera camera = start;
  std::printf("\n%-40s %10s %10s %14s %14s\n", "renderer only, 1280x720, budget 150k", "frame_ms", "+blit_ms", "ids+readRGB", "noids+readRGB");
  for (const auto& [name, scene] : {std::pair<const char*, const Scene*>{"scene as the GUI draws it", &whole},
                                    {"without the grid quad", &no_grid},
                                    {"without points (grid, lines)", &no_points},
                                    {"empty scene (clear + pick read)", &empty},
                                    {"scene at budget 100k", &at100k},
                                    {"scene at budget 50k", &at50k},
                                    {"scene, ceiling cut at 1.5 m", &cut}}) {
    camera = start;
    renderer.render(*scene, camera, 1280, 720);
    (void)renderer.pick(640, 360);
    const int frames = 15;
    t0 = std::chrono::steady_clock::now();
    for (int f = 0; f < frames; ++f) {
      camera.orbit(5.f, 0.f);
      renderer.render(*scene, camera, 1280, 720);
      (void)renderer.pick(640, 360);
    }
    const double plain = msSince(t0) / frames;
    camera = start;
    t0 = std::chrono::steady_clock::now();
    for (int f = 0; f < frames; ++f) {
      camera.orbit(5.f, 0.f);
      renderer.render(*scene, camera, 1280, 720);
      renderer.blitToDefaultFramebuffer(1280, 720);  // as the GUI frame does
      (void)renderer.pick(640, 360);
    }
    const double blit = msSince(t0) / frames;
    // The same without writing the pick-id attachment (only the colour draw buffer bound).
    RenderOptions no_ids;
    no_ids.write_pick_ids = false;
    camera = start;
    t0 = std::chrono::steady_clock::now();
    for (int f = 0; f < frames; ++f) {
      camera.orbit(5.f, 0.f);
      renderer.render(*scene, camera, 1280, 720, no_ids);
      (void)renderer.readColor().size();  // waits (no pick read: the ids are not written)
    }
    const double ids_off = msSince(t0) / frames;
    camera = start;
    t0 = std::chrono::steady_clock::now();
    for (int f = 0; f < frames; ++f) {
      camera.orbit(5.f, 0.f);
      renderer.render(*scene, camera, 1280, 720);
      (void)renderer.readColor().size();  // the same wait, ids written
    }
    const double ids_on = msSince(t0) / frames;
    std::printf("%-40s %10.1f %10.1f %14.1f %14.1f\n", name, plain, blit, ids_on, ids_off);
  }
}

}  // namespace

int main(int argc, char** argv) {
  const int width = 1280, height = 720;
  const std::vector<std::size_t> budgets = {0, 1500000, 300000, 150000};  // 0: every point; 150k is the GUI default
  const std::vector<std::size_t> sizes = {150000, 1000000, 10000000};
  // The idle window first: it forks, before this process starts any thread (printed at the end).
  const std::string idle_window = benchIdleWindow(makeBenchSession(12), 12.0, 10.0);
  auto context = makeOsMesaContext(width, height);
  Renderer renderer;
  std::printf("renderer=%s\nsize=%dx%d\npoint_size=2\nbudgets=0(all),1500000,300000,150000\n"
              "note=timed while other builds share the 2 cores\n\n",
              context->description().c_str(), width, height);
  std::printf("%-10s %-16s %12s %12s %10s %12s\n", "points", "method", "upload_ms", "frame_ms", "fps", "drawn");
  const bool gui_only = argc > 1 && std::string(argv[1]) == "--gui-only";  // only the GuiApp rows
  for (const std::size_t n : gui_only ? std::vector<std::size_t>{} : sizes) {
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
    // As the GUI draws it: budget 150k, render on demand, the adaptive budget while orbiting.
    scene.point_budget = 150000;
    RenderOptions on_demand;
    on_demand.reuse_unchanged = true;
    renderer.render(scene, camera, width, height, on_demand);
    renderer.pick(width / 2, height / 2);
    auto t0 = std::chrono::steady_clock::now();
    const int idle_frames = 20;
    for (int f = 0; f < idle_frames; ++f) {
      renderer.render(scene, camera, width, height, on_demand);
      renderer.pick(width / 2, height / 2);
    }
    const double idle = msSince(t0) / idle_frames;
    std::printf("%-10zu %-16s %12s %12.2f %10.0f %12s\n", n, "idle, on demand", "-", idle, 1000.0 / idle, "(kept)");
    MovingBudget moving;
    const double target = 35.0;
    double worst = 0, sum = 0;
    std::size_t drawn_min = ~std::size_t{0}, drawn_max = 0;
    const int orbit_frames = 30, settle = 10;
    for (int f = 0; f < orbit_frames; ++f) {
      camera.orbit(5.f, 0.f);
      on_demand.max_points = moving.cap();
      const auto t = std::chrono::steady_clock::now();
      const FrameStats st = renderer.render(scene, camera, width, height, on_demand);
      renderer.pick(width / 2, height / 2);
      const double ms = msSince(t);
      moving.update(st.points_drawn, ms, target, std::min<std::size_t>(scene.point_budget, st.points_total));
      if (f < settle) continue;
      sum += ms;
      worst = std::max(worst, ms);
      drawn_min = std::min(drawn_min, st.points_drawn);
      drawn_max = std::max(drawn_max, st.points_drawn);
    }
    const double orbit = sum / (orbit_frames - settle);
    const std::string drawn = std::to_string(drawn_min) + "-" + std::to_string(drawn_max);
    std::printf("%-10zu %-16s %12s %12.1f %10.1f %12s  (worst %.1f ms, target %.0f)\n", n, "orbit, adaptive", "-", orbit, 1000.0 / orbit,
                drawn.c_str(), worst, target);
    // At rest: the rest of the budget added a moving frame's worth at a time, until kept.
    on_demand.max_points = 0;
    on_demand.refine_step = moving.cap();
    double rest_worst = 0, rest_sum = 0;
    int rest_frames = 0;
    FrameStats rest;
    for (int f = 0; f < 20; ++f) {
      const auto t = std::chrono::steady_clock::now();
      rest = renderer.render(scene, camera, width, height, on_demand);
      renderer.pick(width / 2, height / 2);
      if (rest.reused) break;
      const double ms = msSince(t);
      rest_sum += ms;
      rest_worst = std::max(rest_worst, ms);
      ++rest_frames;
    }
    std::printf("%-10zu %-16s %12s %12.1f %10s %12zu  (%d refining frames, worst %.1f ms, then kept)\n", n, "then at rest", "-",
                rest_frames > 0 ? rest_sum / rest_frames : 0.0, "-", rest.points_drawn, rest_frames, rest_worst);
  }
  benchGuiFrames(*context);
  std::printf("%s", idle_window.c_str());
  return 0;
}
