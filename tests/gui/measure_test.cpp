// Measure (#18) through the GUI test driver: a click in measure mode picks the drawn map point
// under the cursor (frontmost, of the points the budget drew, in top view and orbit), shows its
// coordinates and scan, a second click the distance; markers and line in the 3D picture, the label
// over it; Esc and leaving the mode clear; hidden scans cannot be picked. Plus point picking itself
// (pickDrawnPoint) on hand-made scenes. Screenshot: MAPSTATION_MEASURE_DEMO=<garage copy> and
// MAPSTATION_MEASURE_SCREENSHOT=<png>.
#include <gtest/gtest.h>
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <thread>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include "gui_test_driver.hpp"
#include "mapstation/gui/map_editor.hpp"  // worldToPixels
#include "mapstation/gui/measure_tool.hpp"
#include "mapstation/gui/panels.hpp"  // shortcuts()
#include "mapstation/gui/point_pick.hpp"
#include "mapstation/io/point_cloud_io.hpp"
#include "test_data.hpp"

namespace mapstation::gui {
namespace {

using Driver = test::GuiTestDriver;

// Two scans at known places. Scan 0 at (0, 0, 0.5), unrotated: a 5 x 5 floor grid (0.5 m apart,
// world z 0), a "post" point above the floor point (0.5, 0.5) at world z 1.2, and a depth pair at
// world (-1, 0, 0.8) and (1, 0, 0.8) (one behind the other seen along x). Scan 1 at (4, 3, 1),
// turned 90 degrees about z: the same floor grid, so its local (1, 0, -0.5) is world (4, 4, 0.5).
const Eigen::Vector3d kA(1.0, 1.0, 0.0);   // scan 0, local (1, 1, -0.5)
const Eigen::Vector3d kB(4.0, 4.0, 0.5);   // scan 1, local (1, 0, -0.5)
const Eigen::Vector3d kPost(0.5, 0.5, 1.2);
const Eigen::Vector3d kPairNear(1.0, 0.0, 0.8), kPairFar(-1.0, 0.0, 0.8);

session::Session makeMeasureSession(const std::filesystem::path& folder) {
  std::filesystem::create_directories(folder / "scans");
  session::Session s;
  s.name = "measure test";
  for (int i = 0; i < 2; ++i) {
    geometry::PointCloud cloud;
    for (int a = -2; a <= 2; ++a) {
      for (int b = -2; b <= 2; ++b) cloud.points.emplace_back(0.5 * a, 0.5 * b, -0.5);
    }
    if (i == 0) {
      cloud.points.emplace_back(0.5, 0.5, 0.7);
      cloud.points.emplace_back(-1.0, 0.0, 0.3);
      cloud.points.emplace_back(1.0, 0.0, 0.3);
    }
    const std::string file = "scans/scan_" + std::to_string(i) + ".pcd";
    io::writePointCloud(folder / file, cloud);
    session::Scan scan;
    scan.id = i;
    scan.file = file;
    scan.t_begin = 0.1 * i;
    scan.t_end = 0.1 * i + 0.1;
    session::Pose3 pose = session::Pose3::Identity();
    if (i == 1) pose.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    pose.translation() = i == 0 ? Eigen::Vector3d(0, 0, 0.5) : Eigen::Vector3d(4, 3, 1);
    scan.odometry = pose;
    s.scans.push_back(scan);
  }
  session::PoseGraphEdge e;
  e.from = 0;
  e.to = 1;
  s.edges.push_back(e);
  session::saveSession(s, folder);
  return session::loadSession(folder);
}

ImVec2 pixelOf(const Driver& d, const Eigen::Vector3d& world) {
  const Eigen::Vector2f p = worldToPixels(d.app->camera(), d.context->width(), d.context->height(), world.cast<float>());
  return ImVec2(p.x(), p.y());
}

Rgba colourAt(const Driver& d, ImVec2 at) {
  const auto image = d.app->renderer().readColor();
  const int x = static_cast<int>(at.x), y = static_cast<int>(at.y), w = d.app->renderer().width();
  const std::size_t i = (static_cast<std::size_t>(y) * w + x) * 4;
  return {image[i], image[i + 1], image[i + 2], image[i + 3]};
}

// Pixels of `colour` within `radius` of `at` in the 3D picture.
int pixelsOf(const Driver& d, ImVec2 at, int radius, const Rgba& colour) {
  const auto image = d.app->renderer().readColor();
  const int w = d.app->renderer().width(), h = d.app->renderer().height();
  int n = 0;
  for (int y = static_cast<int>(at.y) - radius; y <= static_cast<int>(at.y) + radius; ++y) {
    for (int x = static_cast<int>(at.x) - radius; x <= static_cast<int>(at.x) + radius; ++x) {
      if (x < 0 || y < 0 || x >= w || y >= h) continue;
      const std::size_t i = (static_cast<std::size_t>(y) * w + x) * 4;
      n += image[i] == colour[0] && image[i + 1] == colour[1] && image[i + 2] == colour[2];
    }
  }
  return n;
}

bool logHas(const Driver& d, const std::string& text) {
  for (const auto& line : d.app->state().log) {
    if (line.text.find(text) != std::string::npos) return true;
  }
  return false;
}

// The session open, its clouds loaded, in the top view.
void openInTopView(Driver& d, const std::filesystem::path& dir) {
  makeMeasureSession(dir);
  ASSERT_TRUE(d.app->openSession(dir));
  d.waitForClouds();
  d.tap(GLFW_KEY_T);
  d.frames(2);
  ASSERT_TRUE(d.app->camera().orthographic);
}

TEST(Measure, TwoClicksGiveCoordinatesDistanceMarkersAndLabel) {
  Driver d;
  openInTopView(d, test::freshTempDir("measure_distance"));
  d.tap(GLFW_KEY_M);
  ASSERT_TRUE(d.app->state().measure.active);
  EXPECT_TRUE(d.has("measure/window"));
  const ImVec2 a = pixelOf(d, kA), b = pixelOf(d, kB);
  // Both points lie in the free part of the window (right of the panel, above the log).
  ASSERT_GT(a.x, 410.f);
  ASSERT_GT(b.x, 410.f);
  ASSERT_LT(std::max(a.y, b.y), Driver::kHeight - Driver::kLogHeight);

  // A click 2 px off the point still takes it (points are small targets).
  d.clickAt(ImVec2(a.x + 2.f, a.y - 1.f));
  const auto& m = d.app->state().measure;
  ASSERT_EQ(m.points.size(), 1u) << m.note;
  EXPECT_LT((m.points[0].world - kA).norm(), 1e-4) << m.points[0].world.transpose();
  ASSERT_TRUE(m.points[0].scan);
  EXPECT_EQ(*m.points[0].scan, 0);
  EXPECT_TRUE(d.has("measure/point/1"));
  EXPECT_TRUE(logHas(d, "measure: point 1 at x 1.000  y 1.000  z 0.000 m (scan 0)"));
  d.frames(1);
  EXPECT_EQ(colourAt(d, a), measure_palette::kMarker);

  d.clickAt(b);
  ASSERT_EQ(m.points.size(), 2u) << m.note;
  EXPECT_LT((m.points[1].world - kB).norm(), 1e-4) << m.points[1].world.transpose();
  EXPECT_EQ(*m.points[1].scan, 1);
  const auto dist = measurement(m);
  ASSERT_TRUE(dist);
  const double expected = std::sqrt(3.0 * 3.0 + 3.0 * 3.0 + 0.5 * 0.5);
  EXPECT_NEAR(dist->distance, expected, 1e-4);
  EXPECT_NEAR(dist->horizontal, std::sqrt(18.0), 1e-4);
  EXPECT_NEAR(dist->height, 0.5, 1e-4);
  EXPECT_TRUE(logHas(d, "distance 4.272 m (horizontal 4.243 m, height +0.500 m)"));
  EXPECT_TRUE(d.has("measure/distance"));
  d.frames(1);
  // Markers on both points, the line between them (its middle), the label centred on the middle.
  EXPECT_EQ(colourAt(d, a), measure_palette::kMarker);
  EXPECT_EQ(colourAt(d, b), measure_palette::kMarker);
  EXPECT_GT(pixelsOf(d, a, 7, measure_palette::kRing), 0);
  const ImVec2 mid = pixelOf(d, 0.5 * (kA + kB));
  EXPECT_GT(pixelsOf(d, mid, 2, measure_palette::kLine), 0);
  const ImVec2 label = d.centre("measure/label");
  EXPECT_NEAR(label.x, mid.x, 2.f);
  EXPECT_NEAR(label.y, mid.y, 2.f);

  // A third click starts a new measurement.
  d.clickAt(a);
  EXPECT_EQ(m.points.size(), 1u);
  // Nothing near the cursor: nothing picked, the points stay, the window says why.
  const ImVec2 empty = pixelOf(d, Eigen::Vector3d(2.5, 2.0, 0.0));
  d.clickAt(empty);
  EXPECT_EQ(m.points.size(), 1u);
  EXPECT_NE(m.note.find("no map point"), std::string::npos);

  // Esc leaves the mode and clears: the markers are gone from the picture.
  d.tap(GLFW_KEY_ESCAPE);
  d.frames(1);
  EXPECT_FALSE(m.active);
  EXPECT_TRUE(m.points.empty());
  EXPECT_EQ(pixelsOf(d, a, 7, measure_palette::kMarker), 0);
  EXPECT_EQ(pixelsOf(d, mid, 2, measure_palette::kLine), 0);
  // Measuring is a display matter: the session is unchanged, nothing to undo.
  EXPECT_TRUE(d.app->stack().isClean());
  EXPECT_FALSE(d.app->stack().canUndo());
}

TEST(Measure, ButtonAndShortcutEnterAndLeaveAndLeavingClears) {
  Driver d(test::guiTestPipeline(), test::ClickScroll::IntoPanel);
  openInTopView(d, test::freshTempDir("measure_button"));
  // The shortcut is listed in the Help.
  bool listed = false;
  for (const auto& s : shortcuts()) listed |= std::string(s.keys) == "M";
  EXPECT_TRUE(listed);
  ASSERT_TRUE(d.click("header/view"));
  ASSERT_TRUE(d.click("view/measure"));
  ASSERT_TRUE(d.app->state().measure.active);
  d.clickAt(pixelOf(d, kA));
  EXPECT_EQ(d.app->state().measure.points.size(), 1u);
  // In measure mode a click measures: it selects no scan.
  EXPECT_FALSE(d.app->state().selected_scan);
  ASSERT_TRUE(d.click("view/measure"));  // leave
  EXPECT_FALSE(d.app->state().measure.active);
  EXPECT_TRUE(d.app->state().measure.points.empty());
  d.tap(GLFW_KEY_M);
  EXPECT_TRUE(d.app->state().measure.active);
  EXPECT_TRUE(d.app->state().measure.points.empty());
  d.clickAt(pixelOf(d, kA));
  EXPECT_EQ(d.app->state().measure.points.size(), 1u);
  d.tap(GLFW_KEY_M);
  EXPECT_FALSE(d.app->state().measure.active);
  EXPECT_TRUE(d.app->state().measure.points.empty());
  // Out of measure mode a click picks a scan again.
  d.clickAt(pixelOf(d, kA));
  ASSERT_TRUE(d.app->state().selected_scan);
  EXPECT_EQ(*d.app->state().selected_scan, 0);
}

TEST(Measure, PicksTheFrontmostPointInTopViewAndOrbit) {
  Driver d;
  openInTopView(d, test::freshTempDir("measure_depth"));
  d.tap(GLFW_KEY_M);
  const auto& m = d.app->state().measure;
  // From the top the post hides the floor point under it.
  d.clickAt(pixelOf(d, kPost));
  ASSERT_EQ(m.points.size(), 1u) << m.note;
  EXPECT_LT((m.points[0].world - kPost).norm(), 1e-4) << m.points[0].world.transpose();

  // Orbit (perspective), looking along -x from +x: the pair's near point hides the far one.
  OrbitCamera& cam = d.app->camera();
  cam.orthographic = false;
  cam.target = Eigen::Vector3f(0.f, 0.f, 0.8f);
  cam.yaw = 0.f;
  cam.pitch = 0.f;
  cam.distance = 12.f;
  d.frames(2);
  const ImVec2 near_px = pixelOf(d, kPairNear), far_px = pixelOf(d, kPairFar);
  ASSERT_NEAR(near_px.x, far_px.x, 0.5f);
  ASSERT_NEAR(near_px.y, far_px.y, 0.5f);
  d.clickAt(near_px);
  ASSERT_EQ(m.points.size(), 2u) << m.note;
  EXPECT_LT((m.points[1].world - kPairNear).norm(), 1e-4) << m.points[1].world.transpose();
  // From the other side the other one.
  cam.yaw = static_cast<float>(M_PI);
  d.frames(2);
  d.clickAt(pixelOf(d, kPairFar));
  ASSERT_EQ(m.points.size(), 1u) << m.note;
  EXPECT_LT((m.points[0].world - kPairFar).norm(), 1e-4) << m.points[0].world.transpose();
}

TEST(Measure, PicksOnlyPointsTheBudgetDrew) {
  Driver d;
  openInTopView(d, test::freshTempDir("measure_budget"));
  // 53 points over two layers (28 + 25); a budget of 20 draws ceil(20/53 * n) of each layer's
  // (shuffled) points.
  d.app->state().point_budget = 20;
  d.frames(3);
  const auto& stats = d.app->lastFrame();
  ASSERT_EQ(stats.points_total, 53u);
  const std::size_t drawn0 = drawnPrefix(28, 20, 53), drawn1 = drawnPrefix(25, 20, 53);
  EXPECT_EQ(stats.points_drawn, drawn0 + drawn1);
  d.tap(GLFW_KEY_M);
  const auto& m = d.app->state().measure;
  // Click on each of scan 0's floor points (not those under the post and the pair, which hide
  // them from the top): those drawn are picked, the others give nothing (their neighbours are
  // ~50 px away).
  int picked = 0, refused = 0;
  for (int a = -2; a <= 2; ++a) {
    for (int b = -2; b <= 2; ++b) {
      const Eigen::Vector3d p(0.5 * a, 0.5 * b, 0.0);
      if ((a == 1 && b == 1) || (std::abs(a) == 2 && b == 0)) continue;  // under the post, the pair
      d.app->state().measure.clear();
      d.clickAt(pixelOf(d, p));
      if (m.points.empty()) {
        ++refused;
        continue;
      }
      ++picked;
      EXPECT_LT((m.points[0].world - p).norm(), 1e-4);
    }
  }
  // Which of them were drawn: the prefix of the layer's points (the cloud as displayed).
  const auto cloud = d.app->clouds().get(0);
  ASSERT_TRUE(cloud);
  int floor_drawn = 0;
  for (std::size_t i = 0; i < drawn0; ++i) {
    const Eigen::Vector4f& q = (*cloud)[i];
    const bool under_post = std::abs(q.x() - 0.5f) < 1e-3f && std::abs(q.y() - 0.5f) < 1e-3f;
    const bool under_pair = std::abs(std::abs(q.x()) - 1.f) < 1e-3f && std::abs(q.y()) < 1e-3f;
    floor_drawn += std::abs(q.z() + 0.5f) < 1e-3f && !under_post && !under_pair;
  }
  EXPECT_EQ(picked, floor_drawn);
  EXPECT_EQ(picked + refused, 22);
  EXPECT_GT(refused, 0);  // the budget left some out
}

TEST(Measure, HiddenScansCannotBePicked) {
  Driver d;
  openInTopView(d, test::freshTempDir("measure_hidden"));
  d.tap(GLFW_KEY_M);
  d.app->state().scan_visibility.setShown(1, false);
  d.frames(2);
  d.clickAt(pixelOf(d, kB));
  EXPECT_TRUE(d.app->state().measure.points.empty());
  d.app->state().scan_visibility.showAll();
  d.frames(2);
  d.clickAt(pixelOf(d, kB));
  ASSERT_EQ(d.app->state().measure.points.size(), 1u);
  EXPECT_EQ(*d.app->state().measure.points[0].scan, 1);
}

TEST(Measure, MarkersFollowTheirScanWhenPosesChange) {
  // A test odometry step that moves every pose 1 m up; then undo moves them back.
  Driver d(test::guiTestPipeline(test::withSlowOdometry(pipeline::StepRegistry::standard(), {2, 5, 1.0})));
  openInTopView(d, test::freshTempDir("measure_follow"));
  d.tap(GLFW_KEY_M);
  d.clickAt(pixelOf(d, kB));
  ASSERT_EQ(d.app->state().measure.points.size(), 1u);
  ASSERT_EQ(d.app->jobs().start("odometry", d.app->session()), "");
  d.waitForJob();
  ASSERT_TRUE(d.app->stack().canUndo());
  EXPECT_LT((d.app->state().measure.points[0].world - (kB + Eigen::Vector3d(0, 0, 1))).norm(), 1e-6);
  d.tap(GLFW_KEY_Z, /*ctrl=*/true);
  d.frames(1);
  EXPECT_LT((d.app->state().measure.points[0].world - kB).norm(), 1e-6);
}

// pickDrawnPoint itself, on a scene made by hand.
DrawnPoints twoPointFrame(std::size_t budget) {
  Scene scene;
  PointLayer layer;
  layer.key = 7;
  layer.pick_id = encodePick(PickKind::Scan, 7);
  layer.points = std::make_shared<DisplayPoints>(DisplayPoints{{0.f, 0.f, 0.f, 0.f}, {5.f, 0.f, 0.f, 0.f}});
  layer.model.block<3, 1>(0, 3) = Eigen::Vector3f(1.f, 2.f, 3.f);
  scene.points.push_back(layer);
  OrbitCamera camera;
  camera.target = Eigen::Vector3f(3.5f, 2.f, 3.f);
  camera.distance = 20.f;
  camera.topView();
  return drawnPointsOf(scene, camera, 800, 600, budget);
}

TEST(PointPick, TakesTheDrawnPointNearTheCursorInWorldCoordinates) {
  const DrawnPoints drawn = twoPointFrame(0);
  const auto s = projectToScreen(drawn.camera, 800, 600, Eigen::Vector3f(6.f, 2.f, 3.f));
  ASSERT_TRUE(s);
  const auto pick = pickDrawnPoint(drawn, s->pixel + Eigen::Vector2f(3.f, -2.f));
  ASSERT_TRUE(pick);
  EXPECT_EQ(pick->index, 1u);
  EXPECT_EQ(pick->layer_key, 7u);
  EXPECT_LT((pick->world - Eigen::Vector3f(6.f, 2.f, 3.f)).norm(), 1e-5f);
  EXPECT_LT((pick->local - Eigen::Vector3f(5.f, 0.f, 0.f)).norm(), 1e-5f);
  EXPECT_FALSE(pickDrawnPoint(drawn, s->pixel + Eigen::Vector2f(9.f, 0.f)));  // beyond the radius
}

TEST(PointPick, IgnoresPointsTheBudgetOrTheCeilingLeftOut) {
  DrawnPoints drawn = twoPointFrame(1);  // one point of two: the first
  const auto s1 = projectToScreen(drawn.camera, 800, 600, Eigen::Vector3f(6.f, 2.f, 3.f));
  const auto s0 = projectToScreen(drawn.camera, 800, 600, Eigen::Vector3f(1.f, 2.f, 3.f));
  ASSERT_TRUE(s0 && s1);
  EXPECT_FALSE(pickDrawnPoint(drawn, s1->pixel));
  ASSERT_TRUE(pickDrawnPoint(drawn, s0->pixel));
  drawn.clip_above = 2.5f;  // both at z 3: cut away
  EXPECT_FALSE(pickDrawnPoint(drawn, s0->pixel));
}

TEST(PointPick, BetweenPointsTheNearestOnTheFrontSurfaceWins) {
  // Three points seen from the top: a low one 2 px from the cursor, a high one 5 px away, and a
  // high one 4 px away but 0.2 m lower (same surface within the band).
  Scene scene;
  PointLayer layer;
  layer.point_size = 1.f;
  OrbitCamera camera;
  camera.distance = 10.f;
  camera.topView();
  const float mpp = camera.metresPerPixel(600);
  layer.points = std::make_shared<DisplayPoints>(DisplayPoints{
      {2.f * mpp, 0.f, -3.f, 0.f}, {5.f * mpp, 0.f, 1.f, 0.f}, {-4.f * mpp, 0.f, 0.8f, 0.f}});
  scene.points.push_back(layer);
  const DrawnPoints drawn = drawnPointsOf(scene, camera, 800, 600, 0);
  const auto c = projectToScreen(camera, 800, 600, Eigen::Vector3f::Zero());
  ASSERT_TRUE(c);
  const auto pick = pickDrawnPoint(drawn, c->pixel + Eigen::Vector2f(0.25f, 0.25f));
  ASSERT_TRUE(pick);
  EXPECT_EQ(pick->index, 2u);  // the low one is behind the surface, the 4 px one beats the 5 px one
}

TEST(Measure, DemoScreenshot) {
  const char* demo = std::getenv("MAPSTATION_MEASURE_DEMO");
  const char* out = std::getenv("MAPSTATION_MEASURE_SCREENSHOT");
  if (!demo || !out) GTEST_SKIP() << "set MAPSTATION_MEASURE_DEMO (a copy of demo-out/garage) and MAPSTATION_MEASURE_SCREENSHOT";
  Driver d;
  ASSERT_TRUE(d.app->openSession(demo));
  for (int i = 0; i < 20000 && d.app->cloudLoader().running(); ++i) {
    d.app->frame();
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  d.frames(2);
  d.tap(GLFW_KEY_T);
  d.frames(3);
  d.tap(GLFW_KEY_M);
  d.frames(2);
  // Two points across the garage: drawn points a tenth and nine tenths of the way along the
  // viewport's diagonal (by x + y on the screen), clicked where they were drawn.
  const auto& vp = d.app->state().map_viewport;
  auto& m = d.app->state().measure;
  std::vector<Eigen::Vector2f> seen;
  for (const auto& layer : m.drawn.layers) {
    const std::size_t n = drawnPrefix(layer.points->size(), m.drawn.budget, m.drawn.totalPoints());
    for (std::size_t i = 0; i < n; i += 7) {
      const Eigen::Vector4f& q = (*layer.points)[i];
      const Eigen::Vector3f world = (layer.model * Eigen::Vector4f(q.x(), q.y(), q.z(), 1.f)).head<3>();
      const auto s = projectToScreen(m.drawn.camera, m.drawn.width, m.drawn.height, world);
      if (s && s->pixel.x() > vp[0] + 20 && s->pixel.x() < vp[2] - 20 && s->pixel.y() > vp[1] + 150 && s->pixel.y() < vp[3] - 20) {
        seen.push_back(s->pixel);
      }
    }
  }
  ASSERT_GT(seen.size(), 100u);
  std::sort(seen.begin(), seen.end(), [](const auto& p, const auto& q) { return p.x() + p.y() < q.x() + q.y(); });
  for (const double f : {0.1, 0.9}) {
    const Eigen::Vector2f at = seen[static_cast<std::size_t>(f * static_cast<double>(seen.size() - 1))];
    d.clickAt(ImVec2(at.x(), at.y()));
  }
  ASSERT_EQ(m.points.size(), 2u) << m.note;
  d.frames(3);
  d.captureWindow(out);
  d.frames(1);
  EXPECT_TRUE(std::filesystem::exists(out));
}

}  // namespace
}  // namespace mapstation::gui
