// Headless pixel tests of the renderer (OSMesa): known points, lines and grid cells must come
// out in the expected colours at the expected pixels, with their pick ids.
#include <gtest/gtest.h>

#include "mapstation/gui/camera.hpp"
#include "mapstation/gui/gl_context.hpp"
#include "mapstation/gui/renderer.hpp"
#include "mapstation/gui/scene.hpp"

namespace mapstation::gui {
namespace {

constexpr int kW = 200, kH = 100;

struct Offscreen {
  std::unique_ptr<GlContext> context;
  std::unique_ptr<Renderer> renderer;
  Offscreen() {
    context = makeOsMesaContext(kW, kH);
    renderer = std::make_unique<Renderer>();
  }
};

// Top view, orthographic, 20 m tall on screen (10 px per metre at 100 px height), centred at 0.
OrbitCamera topCamera() {
  OrbitCamera c;
  c.topView();
  c.target = Eigen::Vector3f::Zero();
  c.distance = 10.f / std::tan(c.fov_y * 0.5f);  // half-height 10 m
  return c;
}

Rgba pixel(const std::vector<std::uint8_t>& image, int x, int y) {
  const std::size_t i = (static_cast<std::size_t>(y) * kW + x) * 4;
  return {image[i], image[i + 1], image[i + 2], image[i + 3]};
}

// Screen pixel of world (x, y) for topCamera(): 5 px per metre... computed from the projection.
std::pair<int, int> project(const OrbitCamera& c, float x, float y) {
  const Eigen::Vector4f p = c.viewProjection(kW, kH) * Eigen::Vector4f(x, y, 0.f, 1.f);
  const float nx = p.x() / p.w(), ny = p.y() / p.w();
  return {static_cast<int>((nx * 0.5f + 0.5f) * kW), static_cast<int>((1.f - (ny * 0.5f + 0.5f)) * kH)};
}

std::shared_ptr<const DisplayPoints> blob(float cx, float cy, float z, float intensity) {
  auto pts = std::make_shared<DisplayPoints>();
  for (int i = -3; i <= 3; ++i) {
    for (int j = -3; j <= 3; ++j) pts->emplace_back(cx + 0.05f * i, cy + 0.05f * j, z, intensity);
  }
  return pts;
}

// A 7x7 blob at the origin of its layer, drawn in one fixed colour.
PointLayer solidLayer(std::uint64_t key, Rgba color) {
  PointLayer layer;
  layer.key = key;
  layer.points = blob(0.f, 0.f, 0.f, 0.f);
  layer.override_color = true;
  layer.color = color;
  layer.point_size = 3.f;
  return layer;
}

TEST(RenderPixels, BackgroundPointsAndPickIds) {
  Offscreen o;
  Scene scene;
  scene.background = {10, 20, 30, 255};
  PointLayer red = solidLayer(7, {255, 0, 0, 255});
  red.pick_id = encodePick(PickKind::Scan, 7);
  scene.points.push_back(red);
  const OrbitCamera cam = topCamera();
  const FrameStats stats = o.renderer->render(scene, cam, kW, kH);
  EXPECT_EQ(stats.points_total, 49u);
  EXPECT_EQ(stats.points_drawn, 49u);
  EXPECT_EQ(stats.layers_uploaded, 1u);
  const auto image = o.renderer->readColor();
  const auto [cx, cy] = project(cam, 0.f, 0.f);
  EXPECT_EQ(pixel(image, cx, cy), (Rgba{255, 0, 0, 255}));
  EXPECT_EQ(pixel(image, 5, 5), (Rgba{10, 20, 30, 255}));
  EXPECT_EQ(o.renderer->pick(cx, cy), (Pick{PickKind::Scan, 7}));
  EXPECT_EQ(o.renderer->pick(5, 5).kind, PickKind::None);
  // A second frame with the same revision does not upload again; a new revision does.
  EXPECT_EQ(o.renderer->render(scene, cam, kW, kH).layers_uploaded, 0u);
  scene.points[0].revision = 1;
  EXPECT_EQ(o.renderer->render(scene, cam, kW, kH).layers_uploaded, 1u);
}

TEST(RenderPixels, ModelMatrixMovesPointsWithoutUpload) {
  Offscreen o;
  Scene scene;
  PointLayer layer = solidLayer(1, {0, 255, 0, 255});
  layer.model(0, 3) = 5.f;  // 5 m along +x
  scene.points.push_back(layer);
  const OrbitCamera cam = topCamera();
  o.renderer->render(scene, cam, kW, kH);
  const auto image = o.renderer->readColor();
  const auto [x0, y0] = project(cam, 0.f, 0.f);
  const auto [x5, y5] = project(cam, 5.f, 0.f);
  EXPECT_GT(x5, x0 + 20);  // +x is to the right in the top view
  EXPECT_EQ(pixel(image, x5, y5), (Rgba{0, 255, 0, 255}));
  EXPECT_NE(pixel(image, x0, y0), (Rgba{0, 255, 0, 255}));
}

TEST(RenderPixels, HeightAndIntensityRamp) {
  Offscreen o;
  Scene scene;
  scene.height_range = {0.f, 4.f};
  PointLayer low, high;
  low.key = 1;
  low.points = blob(-5.f, 0.f, 0.f, 0.f);  // z at the bottom of the range: blue
  low.point_size = 3.f;
  high.key = 2;
  high.points = blob(5.f, 0.f, 4.f, 0.f);  // top: red
  high.point_size = 3.f;
  scene.points = {low, high};
  const OrbitCamera cam = topCamera();
  o.renderer->render(scene, cam, kW, kH);
  auto image = o.renderer->readColor();
  const auto [xl, yl] = project(cam, -5.f, 0.f);
  const auto [xh, yh] = project(cam, 5.f, 0.f);
  EXPECT_EQ(pixel(image, xl, yl), (Rgba{0, 0, 255, 255}));
  EXPECT_EQ(pixel(image, xh, yh), (Rgba{255, 0, 0, 255}));
  // Intensity in the middle of its range: green (the ramp's centre stop).
  scene.coloring = PointColoring::Intensity;
  scene.intensity_range = {0.f, 100.f};
  scene.points[0].points = blob(-5.f, 0.f, 0.f, 50.f);
  scene.points[0].revision = 1;
  o.renderer->render(scene, cam, kW, kH);
  image = o.renderer->readColor();
  EXPECT_EQ(pixel(image, xl, yl), (Rgba{0, 255, 0, 255}));
  // The ceiling cut hides the high points.
  scene.clip_above = 2.f;
  o.renderer->render(scene, cam, kW, kH);
  image = o.renderer->readColor();
  EXPECT_EQ(pixel(image, xh, yh), scene.background);
}

TEST(RenderPixels, LinesCarryColourAndPickId) {
  Offscreen o;
  Scene scene;
  LineLayer lines;
  lines.key = 2;
  lines.width = 3.f;
  const std::int32_t id = encodePick(PickKind::Loop, 12);
  lines.vertices.push_back({Eigen::Vector3f(-8, 2, 0), {255, 200, 0, 255}, id});
  lines.vertices.push_back({Eigen::Vector3f(8, 2, 0), {255, 200, 0, 255}, id});
  scene.lines.push_back(lines);
  const OrbitCamera cam = topCamera();
  o.renderer->render(scene, cam, kW, kH);
  const auto image = o.renderer->readColor();
  const auto [x, y] = project(cam, 0.f, 2.f);
  EXPECT_EQ(pixel(image, x, y), (Rgba{255, 200, 0, 255}));
  EXPECT_EQ(o.renderer->pick(x, y), (Pick{PickKind::Loop, 12}));
  // pickNear finds the line from a few pixels off.
  EXPECT_EQ(o.renderer->pickNear(x, y + 4, 6), (Pick{PickKind::Loop, 12}));
}

TEST(RenderPixels, GridCellsAsTexturedQuad) {
  Offscreen o;
  Scene scene;
  GridLayer g;
  g.width = 2;
  g.height = 2;
  g.resolution = 5.0;
  g.origin_x = -5.0;
  g.origin_y = -5.0;
  // Row 0 is the bottom row (map_server): bottom-left black, bottom-right white,
  // top-left gray, top-right transparent.
  g.cells = {Rgba{0, 0, 0, 255}, Rgba{255, 255, 255, 255}, Rgba{128, 128, 128, 255}, Rgba{0, 0, 0, 0}};
  g.pick_id = encodePick(PickKind::Grid, 0);
  scene.grid = g;
  const OrbitCamera cam = topCamera();
  o.renderer->render(scene, cam, kW, kH);
  const auto image = o.renderer->readColor();
  auto at = [&](float x, float y) {
    const auto [px, py] = project(cam, x, y);
    return pixel(image, px, py);
  };
  EXPECT_EQ(at(-2.5f, -2.5f), (Rgba{0, 0, 0, 255}));
  EXPECT_EQ(at(2.5f, -2.5f), (Rgba{255, 255, 255, 255}));
  EXPECT_EQ(at(-2.5f, 2.5f), (Rgba{128, 128, 128, 255}));
  EXPECT_EQ(at(2.5f, 2.5f), scene.background);  // transparent cells are discarded
  const auto [gx, gy] = project(cam, -2.5f, -2.5f);
  EXPECT_EQ(o.renderer->pick(gx, gy).kind, PickKind::Grid);
}

TEST(RenderPixels, BudgetDrawsAShareOfEveryLayer) {
  Offscreen o;
  Scene scene;
  for (int k = 0; k < 4; ++k) {
    PointLayer l;
    l.key = static_cast<std::uint64_t>(k);
    l.points = blob(static_cast<float>(k), 0.f, 0.f, 0.f);
    scene.points.push_back(l);
  }
  scene.point_budget = 98;  // half of 4 x 49
  const FrameStats stats = o.renderer->render(scene, topCamera(), kW, kH);
  EXPECT_EQ(stats.points_total, 196u);
  EXPECT_EQ(stats.points_drawn, 100u);  // ceil(49 / 2) = 25 per layer
  // Layers that leave the scene free their buffers.
  scene.points.resize(1);
  o.renderer->render(scene, topCamera(), kW, kH);
  EXPECT_EQ(o.renderer->cachedLayers(), 1u);
}

}  // namespace
}  // namespace mapstation::gui
