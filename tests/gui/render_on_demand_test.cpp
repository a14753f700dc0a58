// Render on demand and the adaptive point budget: an unchanged picture is kept (the renderer's
// render counter does not move, the pixels and pick ids stay), anything that changes the picture
// (camera, size, a layer's colour or model, line vertices, the grid, the budget, the colouring)
// draws again; the GUI keeps idle frames and re-renders on camera moves, selection, colouring
// and view switches; MovingBudget scales toward its target.
#include <gtest/gtest.h>
#include <imgui.h>

#include <chrono>
#include <random>
#include <thread>

#include "gui_test_session.hpp"
#include "mapstation/gui/camera.hpp"
#include "mapstation/gui/gl_context.hpp"
#include "mapstation/gui/gui_app.hpp"
#include "mapstation/gui/renderer.hpp"
#include "mapstation/gui/scene.hpp"
#include "test_data.hpp"

namespace mapstation::gui {
namespace {

constexpr int kW = 200, kH = 100;

OrbitCamera topCamera() {
  OrbitCamera c;
  c.topView();
  c.target = Eigen::Vector3f::Zero();
  c.distance = 10.f / std::tan(c.fov_y * 0.5f);  // half-height 10 m
  return c;
}

std::pair<int, int> project(const OrbitCamera& c, float x, float y, float z = 0.f) {
  const Eigen::Vector4f p = c.viewProjection(kW, kH) * Eigen::Vector4f(x, y, z, 1.f);
  const float nx = p.x() / p.w(), ny = p.y() / p.w();
  return {static_cast<int>((nx * 0.5f + 0.5f) * kW), static_cast<int>((1.f - (ny * 0.5f + 0.5f)) * kH)};
}

Rgba pixel(const std::vector<std::uint8_t>& image, int x, int y) {
  const std::size_t i = (static_cast<std::size_t>(y) * kW + x) * 4;
  return {image[i], image[i + 1], image[i + 2], image[i + 3]};
}

PointLayer blobLayer(std::uint64_t key, Rgba color, float cx, float z = 0.f) {
  auto pts = std::make_shared<DisplayPoints>();
  for (int i = -3; i <= 3; ++i) {
    for (int j = -3; j <= 3; ++j) pts->emplace_back(cx + 0.05f * i, 0.05f * j, z, 0.f);
  }
  PointLayer layer;
  layer.key = key;
  layer.points = pts;
  layer.override_color = true;
  layer.color = color;
  layer.point_size = 3.f;
  layer.pick_id = encodePick(PickKind::Scan, static_cast<std::int64_t>(key));
  return layer;
}

struct Offscreen {
  std::unique_ptr<GlContext> context = makeOsMesaContext(kW, kH);
  Renderer renderer;
  RenderOptions on_demand;
  Offscreen() { on_demand.reuse_unchanged = true; }
};

TEST(RenderOnDemand, UnchangedFrameIsKeptWithItsPixelsAndPickIds) {
  Offscreen o;
  Scene scene;
  scene.points.push_back(blobLayer(3, {255, 0, 0, 255}, 0.f));
  const OrbitCamera cam = topCamera();
  const FrameStats first = o.renderer.render(scene, cam, kW, kH, o.on_demand);
  EXPECT_FALSE(first.reused);
  EXPECT_EQ(o.renderer.renders(), 1u);
  for (int i = 0; i < 3; ++i) {
    const FrameStats again = o.renderer.render(scene, cam, kW, kH, o.on_demand);
    EXPECT_TRUE(again.reused);
    EXPECT_EQ(again.points_drawn, first.points_drawn);
    EXPECT_EQ(again.layers_uploaded, 0u);
  }
  EXPECT_EQ(o.renderer.renders(), 1u);
  const auto [cx, cy] = project(cam, 0.f, 0.f);
  EXPECT_EQ(pixel(o.renderer.readColor(), cx, cy), (Rgba{255, 0, 0, 255}));
  EXPECT_EQ(o.renderer.pick(cx, cy), (Pick{PickKind::Scan, 3}));
  // Without reuse_unchanged (screenshots, pixel tests) every call draws.
  o.renderer.render(scene, cam, kW, kH);
  EXPECT_EQ(o.renderer.renders(), 2u);
  // invalidate() and clearCaches() force the next frame.
  o.renderer.invalidate();
  EXPECT_FALSE(o.renderer.render(scene, cam, kW, kH, o.on_demand).reused);
  o.renderer.clearCaches();
  EXPECT_FALSE(o.renderer.render(scene, cam, kW, kH, o.on_demand).reused);
  EXPECT_EQ(o.renderer.renders(), 4u);
}

TEST(RenderOnDemand, EveryChangeOfThePictureDrawsAgain) {
  Offscreen o;
  Scene scene;
  scene.background = {10, 20, 30, 255};
  scene.points.push_back(blobLayer(3, {255, 0, 0, 255}, 0.f));
  LineLayer line;
  line.key = 1;
  line.primitive = Primitive::Lines;
  line.width = 3.f;
  LineVertex a, b;
  a.position = Eigen::Vector3f(-8.f, 5.f, 0.f);
  b.position = Eigen::Vector3f(8.f, 5.f, 0.f);
  a.color = b.color = {0, 255, 0, 255};
  line.vertices = {a, b};
  scene.lines.push_back(line);
  OrbitCamera cam = topCamera();
  o.renderer.render(scene, cam, kW, kH, o.on_demand);
  std::uint64_t renders = o.renderer.renders();
  auto expectDrawn = [&](const char* what) {
    const FrameStats s = o.renderer.render(scene, cam, kW, kH, o.on_demand);
    EXPECT_FALSE(s.reused) << what;
    EXPECT_EQ(o.renderer.renders(), ++renders) << what;
    EXPECT_TRUE(o.renderer.render(scene, cam, kW, kH, o.on_demand).reused) << what << " (then kept)";
    return o.renderer.readColor();
  };

  // The camera: the blob moves on screen.
  cam.target = Eigen::Vector3f(2.f, 0.f, 0.f);
  auto image = expectDrawn("camera");
  auto [cx, cy] = project(cam, 0.f, 0.f);
  EXPECT_EQ(pixel(image, cx, cy), (Rgba{255, 0, 0, 255}));
  const auto [ox, oy] = project(topCamera(), 0.f, 0.f);
  EXPECT_EQ(pixel(image, ox, oy), (Rgba{10, 20, 30, 255}));

  // A layer's colour (a selection highlight) under the same revision.
  scene.points[0].color = {0, 0, 255, 255};
  image = expectDrawn("layer colour");
  EXPECT_EQ(pixel(image, cx, cy), (Rgba{0, 0, 255, 255}));

  // A layer's model matrix (a pose change).
  scene.points[0].model(0, 3) = 1.f;
  image = expectDrawn("model");
  std::tie(cx, cy) = project(cam, 1.f, 0.f);
  EXPECT_EQ(pixel(image, cx, cy), (Rgba{0, 0, 255, 255}));

  // Line vertices changed without a revision (an animation frame).
  scene.lines[0].vertices[0].color = scene.lines[0].vertices[1].color = {255, 255, 0, 255};
  scene.lines[0].revision = 1;  // the renderer uploads on revisions; the signature sees the colour too
  image = expectDrawn("line colour");
  const auto [lx, ly] = project(cam, 0.f, 5.f);
  EXPECT_EQ(pixel(image, lx, ly), (Rgba{255, 255, 0, 255}));
  scene.lines[0].vertices[0].position.y() = 5.5f;  // same revision: still a new picture
  expectDrawn("line vertex position");

  // Colouring, background, ranges, cut, budget, size.
  scene.coloring = PointColoring::Intensity;
  expectDrawn("colouring");
  scene.background = {0, 0, 0, 255};
  image = expectDrawn("background");
  EXPECT_EQ(pixel(image, 2, 2), (Rgba{0, 0, 0, 255}));
  scene.height_range = {0.f, 1.f};
  expectDrawn("height range");
  scene.clip_above = -1.f;
  image = expectDrawn("ceiling cut");
  EXPECT_EQ(pixel(image, cx, cy), (Rgba{0, 0, 0, 255})) << "the blob is above the cut";
  scene.clip_above = 1e30f;
  expectDrawn("cut lifted");
  scene.point_budget = 10;
  expectDrawn("budget");
  RenderOptions capped = o.on_demand;
  capped.max_points = 5;
  const FrameStats c = o.renderer.render(scene, cam, kW, kH, capped);
  EXPECT_FALSE(c.reused);
  EXPECT_EQ(c.points_drawn, 5u);
  EXPECT_EQ(c.budget, 5u);
  ++renders;
  EXPECT_FALSE(o.renderer.render(scene, cam, kW, kH, o.on_demand).reused) << "the cap lifted";
  ++renders;
  EXPECT_EQ(o.renderer.render(scene, cam, kW, kH, o.on_demand).points_drawn, 10u);

  // A new point layer, new data under the same key, the grid.
  scene.points.push_back(blobLayer(4, {0, 255, 255, 255}, -4.f));
  expectDrawn("new layer");
  scene.points[1].points = blobLayer(4, {0, 255, 255, 255}, -5.f).points;
  scene.points[1].revision = 1;
  expectDrawn("new points");
  GridLayer grid;
  grid.width = grid.height = 2;
  grid.cells.assign(4, Rgba{128, 128, 128, 255});
  grid.resolution = 1.0;
  grid.origin_x = 6.0;
  scene.grid = grid;
  expectDrawn("grid");
  scene.grid->revision = 1;
  scene.grid->cells[0] = {255, 255, 255, 255};
  expectDrawn("grid revision");
  scene.grid->origin_y = 1.0;
  expectDrawn("grid placement");
  scene.grid.reset();
  expectDrawn("grid gone");

  // The size.
  o.renderer.render(scene, cam, kW / 2, kH, o.on_demand);
  EXPECT_EQ(o.renderer.renders(), ++renders);
  EXPECT_FALSE(o.renderer.render(scene, cam, kW, kH, o.on_demand).reused);
}

TEST(RenderOnDemand, CeilingCutInTheVertexShaderDropsWholePoints) {
  Offscreen o;
  Scene scene;
  scene.background = {0, 0, 0, 255};
  scene.points.push_back(blobLayer(1, {255, 0, 0, 255}, -3.f, 0.5f));  // below the cut
  scene.points.push_back(blobLayer(2, {0, 255, 0, 255}, 3.f, 2.5f));   // above it
  scene.points[1].point_size = 6.f;  // a wide point must not leave a partial square either
  scene.clip_above = 2.f;
  const OrbitCamera cam = topCamera();
  o.renderer.render(scene, cam, kW, kH);
  const auto image = o.renderer.readColor();
  std::size_t green = 0, red = 0;
  for (int y = 0; y < kH; ++y) {
    for (int x = 0; x < kW; ++x) {
      const Rgba p = pixel(image, x, y);
      green += p == Rgba{0, 255, 0, 255};
      red += p == Rgba{255, 0, 0, 255};
    }
  }
  EXPECT_EQ(green, 0u);
  EXPECT_GT(red, 8u);
  const auto [gx, gy] = project(cam, 3.f, 0.f, 2.5f);
  EXPECT_EQ(o.renderer.pick(gx, gy), Pick{}) << "no pick id either";
}

// Progressive refinement: a capped frame, then steps that add only the missing points, end in
// the same pixels and pick ids as one full render (the layers lie at different heights, so there
// are no depth ties), with the on-top lines still on top.
TEST(RenderOnDemand, RefinementEndsInTheFullPicture) {
  Offscreen o;
  Scene scene;
  scene.background = {0, 0, 0, 255};
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-9.f, 9.f);
  for (int k = 0; k < 3; ++k) {
    auto pts = std::make_shared<DisplayPoints>();
    for (int i = 0; i < 3000; ++i) pts->emplace_back(u(rng), 0.5f * u(rng), 0.3f * k, 0.f);
    PointLayer layer;
    layer.key = static_cast<std::uint64_t>(k);
    layer.points = pts;
    layer.override_color = true;
    layer.color = {static_cast<std::uint8_t>(80 * (k + 1)), 40, static_cast<std::uint8_t>(200 - 60 * k), 255};
    layer.pick_id = encodePick(PickKind::Scan, k);
    scene.points.push_back(layer);
  }
  LineLayer below, on_top;
  below.key = 1;
  on_top.key = 2;
  on_top.on_top = true;
  LineVertex a, b;
  a.position = Eigen::Vector3f(-9.f, -2.f, 0.1f);
  b.position = Eigen::Vector3f(9.f, 2.f, 0.1f);
  a.color = b.color = {0, 255, 0, 255};
  below.vertices = {a, b};
  a.position.y() = 2.f;
  b.position.y() = -2.f;
  a.color = b.color = {255, 255, 255, 255};
  on_top.vertices = {a, b};
  scene.lines = {below, on_top};
  scene.point_budget = 6000;
  const OrbitCamera cam = topCamera();

  o.renderer.render(scene, cam, kW, kH);
  const auto full = o.renderer.readColor();
  const Pick full_pick = o.renderer.pick(kW / 2 + 7, kH / 2 + 3);

  RenderOptions capped = o.on_demand;
  capped.max_points = 1000;
  EXPECT_EQ(o.renderer.render(scene, cam, kW, kH, capped).points_drawn, 1002u);  // ceil per layer
  EXPECT_NE(o.renderer.readColor(), full);
  RenderOptions refining = o.on_demand;
  refining.refine_step = 1500;
  std::vector<std::size_t> drawn;
  for (int i = 0; i < 10; ++i) {
    const FrameStats s = o.renderer.render(scene, cam, kW, kH, refining);
    if (s.reused) break;
    EXPECT_TRUE(s.refined);
    drawn.push_back(s.points_drawn);
  }
  EXPECT_EQ(drawn, (std::vector<std::size_t>{2502u, 4002u, 5502u, 6000u}));
  EXPECT_EQ(o.renderer.readColor(), full);
  EXPECT_EQ(o.renderer.pick(kW / 2 + 7, kH / 2 + 3), full_pick);
  // A changed picture is drawn whole, never refined.
  scene.points[0].color = {255, 0, 0, 255};
  const FrameStats changed = o.renderer.render(scene, cam, kW, kH, refining);
  EXPECT_FALSE(changed.refined);
  EXPECT_EQ(changed.points_drawn, 6000u);
}

TEST(MovingBudget, ScalesTowardTheTargetInBoundedStepsAndLiftsAtTheFullBudget) {
  MovingBudget b;
  b.update(150000, 30.0, 35.0, 150000);  // fits: no cap
  EXPECT_EQ(b.cap(), 0u);
  b.update(150000, 70.0, 35.0, 150000);  // twice the target: half
  EXPECT_EQ(b.cap(), 75000u);
  b.update(75000, 350.0, 35.0, 150000);  // far too slow: at most halved per frame
  EXPECT_EQ(b.cap(), 37500u);
  b.update(37500, 1000.0, 35.0, 150000);
  b.update(20000, 1000.0, 35.0, 150000);
  EXPECT_EQ(b.cap(), MovingBudget::kMinPoints) << "never below the floor";
  b.update(20000, 10.0, 35.0, 150000);  // fast again: grows by at most 25 %
  EXPECT_EQ(b.cap(), 25000u);
  for (int i = 0; i < 20; ++i) b.update(b.cap() > 0 ? b.cap() : 150000, 10.0, 35.0, 150000);
  EXPECT_EQ(b.cap(), 0u) << "the full budget fits again";
  b.update(150000, 70.0, 35.0, 150000);
  b.reset();
  EXPECT_EQ(b.cap(), 0u);
}

// The GUI: idle frames keep the 3D view; a camera move, a selection, the colouring and a view
// switch draw it again.
TEST(RenderOnDemand, GuiKeepsIdleFramesAndRedrawsOnChanges) {
  const auto dir = test::freshTempDir("gui_on_demand");
  test::makeGuiTestSession(dir, 4, 2);
  auto context = makeOsMesaContext(1280, 900);
  GuiApp app(*context, GuiPlatform::Headless);
  ASSERT_TRUE(app.openSession(dir));
  for (int i = 0; i < 400 && (app.cloudLoader().running() || app.clouds().size() < 4); ++i) {
    app.frame();
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  for (int i = 0; i < 5; ++i) app.frame();
  ASSERT_GT(app.lastFrame().points_drawn, 0u);
  const std::uint64_t idle = app.renderer().renders();
  const auto before = app.renderer().readColor();
  for (int i = 0; i < 5; ++i) app.frame();
  EXPECT_EQ(app.renderer().renders(), idle) << "nothing changed: the 3D view is kept";
  EXPECT_TRUE(app.lastFrame().reused);
  EXPECT_GT(app.lastFrame().points_drawn, 0u) << "the kept frame's numbers";

  app.camera().orbit(40.f, 0.f);
  app.frame();
  EXPECT_EQ(app.renderer().renders(), idle + 1) << "the camera moved";
  EXPECT_NE(app.renderer().readColor(), before);
  for (int i = 0; i < 10; ++i) app.frame();  // at rest: refines when the moving frame was capped
  const std::uint64_t rested = app.renderer().renders();
  app.frame();
  EXPECT_EQ(app.renderer().renders(), rested);

  const auto ids = app.session().scans;
  ASSERT_FALSE(ids.empty());
  app.state().selected_scan = ids.front().id;
  app.frame();
  EXPECT_EQ(app.renderer().renders(), rested + 1) << "the selection highlight";
  app.frame();
  EXPECT_EQ(app.renderer().renders(), rested + 1);

  app.state().coloring = PointColoring::Intensity;
  app.frame();
  EXPECT_EQ(app.renderer().renders(), rested + 2) << "the colouring";

  app.state().view = View::Graph;
  app.state().request_frame = true;
  app.frame();
  EXPECT_GE(app.renderer().renders(), rested + 3) << "the view switch";

  // Off: every frame draws.
  app.state().render_on_demand = false;
  const std::uint64_t n = app.renderer().renders();
  for (int i = 0; i < 3; ++i) app.frame();
  EXPECT_EQ(app.renderer().renders(), n + 3);
}

}  // namespace
}  // namespace mapstation::gui
