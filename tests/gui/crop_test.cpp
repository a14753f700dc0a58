// Select and crop (#18), driven headlessly like an operator: the Crop tool on (C), a box dragged
// over the floor of one scan in the top view, the points there highlighted, "Delete selected"
// makes them vanish from the picture (one undo, unsaved changes), undo brings them back, redo,
// save and reopen keep the deletion, and the map export leaves those points out. The crop takes
// only what the operator could see: nothing above the ceiling cut, nothing of hidden scans or of
// scans an isolated one hides, and a scan's points where the view drew it.
// MAPSTATION_CROP_SESSION=<a copy of demo-out/garage> MAPSTATION_CROP_SCREENSHOT=<png> also
// renders the screenshot of screenshots/crop.png.
#include <gtest/gtest.h>
#include <imgui.h>

#include <cstdlib>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>  // key numbers (the headless platform maps keys like the GLFW backend)

#include "gui_test_driver.hpp"
#include "gui_test_session.hpp"
#include "mapstation/gui/crop_tool.hpp"
#include "mapstation/gui/map_editor.hpp"
#include "mapstation/gui/pick_id.hpp"
#include "mapstation/io/point_cloud_io.hpp"
#include "mapstation/pipeline/map_export.hpp"
#include "mapstation/session/point_deletions.hpp"
#include "run_mapstation.hpp"
#include "test_data.hpp"

namespace mapstation::gui {
namespace {

using test::GuiTestDriver;

constexpr Rgba kBackground = {24, 26, 30, 255};  // Scene::background
constexpr Rgba kHighlightColor = {210, 255, 0, 255};

// A world rectangle on the floor (z = 0) where only scan 0's floor lies (the scans' floors span
// x in [2i - 2, 2i + 2], y in [-2, 2]; the trajectory runs along y = 0).
constexpr double kX0 = -1.7, kX1 = -0.6, kY0 = -1.6, kY1 = -0.5;

struct PixelBox {
  int x0, y0, x1, y1;
};

// The rectangle's pixels as the camera draws it now (top view: an axis-aligned rectangle).
PixelBox pixelsOf(const GuiTestDriver& d, double x0, double y0, double x1, double y1) {
  const auto w = d.context->width(), h = d.context->height();
  const Eigen::Vector2f a = worldToPixels(d.app->camera(), w, h, Eigen::Vector3f(float(x0), float(y0), 0.f));
  const Eigen::Vector2f b = worldToPixels(d.app->camera(), w, h, Eigen::Vector3f(float(x1), float(y1), 0.f));
  return {int(std::min(a.x(), b.x())), int(std::min(a.y(), b.y())), int(std::max(a.x(), b.x())), int(std::max(a.y(), b.y()))};
}

// Pixels in the box that are not the background (the points drawn there), or of one colour.
std::size_t countPixels(const GuiTestDriver& d, const PixelBox& box, const Rgba* colour = nullptr) {
  const auto image = d.app->renderer().readColor();
  const int w = d.app->renderer().width();
  std::size_t n = 0;
  for (int y = std::max(0, box.y0); y <= box.y1 && y < d.app->renderer().height(); ++y)
    for (int x = std::max(0, box.x0); x <= box.x1 && x < w; ++x) {
      const std::uint8_t* p = &image[4 * (static_cast<std::size_t>(y) * w + x)];
      const Rgba c = {p[0], p[1], p[2], 255};
      n += colour ? (c == *colour) : (c != kBackground);
    }
  return n;
}

// The drawn points of the floor rectangle, a little inside it (box edges round to pixels).
std::size_t pointsPixelsInside(const GuiTestDriver& d) {
  return countPixels(d, pixelsOf(d, kX0 + 0.1, kY0 + 0.1, kX1 - 0.1, kY1 - 0.1));
}

// A control region the crop does not touch: scan 3's floor and wall far to the right.
std::size_t controlPixels(const GuiTestDriver& d) { return countPixels(d, pixelsOf(d, 6.5, -1.5, 8.0, 1.5)); }

void drag(GuiTestDriver& d, ImVec2 from, ImVec2 to) {
  ImGuiIO& io = ImGui::GetIO();
  io.MousePos = from;
  d.frame();
  io.MouseDown[0] = true;
  d.frame();
  for (int k = 1; k <= 4; ++k) {
    io.MousePos = ImVec2(from.x + (to.x - from.x) * k / 4.f, from.y + (to.y - from.y) * k / 4.f);
    d.frame();
  }
  io.MouseDown[0] = false;
  d.frame();
  d.frames(2);
}

void topView(GuiTestDriver& d) {
  d.key(GLFW_KEY_T);
  d.frames(4);
}

// The box dragged over the floor rectangle (screen corners of its world corners).
void dragOverRectangle(GuiTestDriver& d) {
  const PixelBox b = pixelsOf(d, kX0, kY0, kX1, kY1);
  drag(d, ImVec2(float(b.x0), float(b.y0)), ImVec2(float(b.x1), float(b.y1)));
}

std::size_t inRectangle(const geometry::PointCloud& cloud, double margin) {
  std::size_t n = 0;
  for (const auto& p : cloud.points) {
    n += p.x() > kX0 + margin && p.x() < kX1 - margin && p.y() > kY0 + margin && p.y() < kY1 - margin;
  }
  return n;
}

TEST(CropTool, BoxSelectDeleteUndoSaveReopenAndExport) {
  const auto dir = test::freshTempDir("gui_crop");
  test::makeGuiTestSession(dir, 4, 0);
  GuiTestDriver d(test::guiTestPipeline(), test::ClickScroll::IntoPanel);
  ASSERT_TRUE(d.app->openSession(dir));
  d.waitForClouds();
  d.app->state().point_size = 3.f;
  topView(d);
  const std::size_t before = pointsPixelsInside(d), control = controlPixels(d);
  ASSERT_GT(before, 50u) << "the floor is drawn in the rectangle";
  ASSERT_GT(control, 50u);

  // The tool from its button (Crop section) and its shortcut.
  ASSERT_TRUE(d.click("header/crop"));
  ASSERT_TRUE(d.click("crop/tool"));
  EXPECT_TRUE(d.app->state().crop.active);
  d.key(GLFW_KEY_C);
  EXPECT_FALSE(d.app->state().crop.active);
  d.key(GLFW_KEY_C);
  ASSERT_TRUE(d.app->state().crop.active);

  // Drag: the camera stays put (no orbit), the points inside are selected and highlighted.
  const Eigen::Vector3f target = d.app->camera().target;
  const float yaw = d.app->camera().yaw;
  dragOverRectangle(d);
  EXPECT_EQ(d.app->camera().target, target);
  EXPECT_EQ(d.app->camera().yaw, yaw);
  const CropUi& crop = d.app->state().crop;
  EXPECT_GT(crop.selected_points, 50u);
  EXPECT_EQ(crop.selected_scans, 1u) << crop.status;
  ASSERT_TRUE(d.app->cropTool().selection());
  EXPECT_EQ(d.app->cropTool().selection()->deletions.at(0).scan, 0);
  const PixelBox box = pixelsOf(d, kX0, kY0, kX1, kY1);
  EXPECT_GT(countPixels(d, box, &kHighlightColor), 50u);
  EXPECT_EQ(countPixels(d, pixelsOf(d, 6.5, -1.5, 8.0, 1.5), &kHighlightColor), 0u);
  EXPECT_TRUE(d.app->session().point_deletions.empty());  // selecting changes nothing
  EXPECT_FALSE(d.app->hasUnsavedChanges());

  // Delete: one undoable edit; the pixels there vanish, the rest stays.
  ASSERT_TRUE(d.click("crop/delete"));
  d.frames(3);
  ASSERT_EQ(d.app->session().point_deletions.size(), 1u);
  EXPECT_TRUE(d.app->hasUnsavedChanges());
  EXPECT_NE(d.app->stack().undoLabel().find("crop"), std::string::npos);
  EXPECT_EQ(pointsPixelsInside(d), 0u);
  EXPECT_EQ(controlPixels(d), control);
  EXPECT_EQ(d.app->state().crop.selected_points, 0u);

  // Undo brings them back, redo takes them away again.
  d.key(GLFW_KEY_Z, true);
  d.frames(3);
  EXPECT_TRUE(d.app->session().point_deletions.empty());
  EXPECT_EQ(pointsPixelsInside(d), before);
  d.key(GLFW_KEY_Z, true, true);
  d.frames(3);
  EXPECT_EQ(d.app->session().point_deletions.size(), 1u);
  EXPECT_EQ(pointsPixelsInside(d), 0u);

  // Save, reopen: the deletion is kept and the view still leaves the points out.
  d.key(GLFW_KEY_S, true);
  EXPECT_FALSE(d.app->hasUnsavedChanges());
  EXPECT_NE(test::readFileText(dir / "session.json").find("point_deletions"), std::string::npos);
  ASSERT_TRUE(d.app->openSession(dir));
  d.waitForClouds();
  topView(d);
  ASSERT_EQ(d.app->session().point_deletions.size(), 1u);
  EXPECT_EQ(pointsPixelsInside(d), 0u);
  EXPECT_GT(controlPixels(d), 50u);

  // The map export leaves exactly scan 0's floor points in the box out.
  pipeline::Progress progress;
  pipeline::MapExportReport report;
  const auto map = pipeline::buildMergedMap(d.app->session(), pipeline::MapExportOptions{}, progress, &report);
  session::Session plain = d.app->session();
  plain.point_deletions.clear();
  const auto full = pipeline::buildMergedMap(plain, pipeline::MapExportOptions{}, progress);
  EXPECT_GT(report.points_deleted, 50u);
  EXPECT_EQ(map.size() + report.points_deleted, full.size());
  EXPECT_EQ(inRectangle(map, 0.05), 0u);
  EXPECT_EQ(inRectangle(full, -0.1) - inRectangle(map, -0.1), report.points_deleted);  // nothing outside went
}

TEST(CropTool, SelectedScanOnlyLeavesTheOtherScansAlone) {
  const auto dir = test::freshTempDir("gui_crop_scope");
  test::makeGuiTestSession(dir, 4, 0);
  GuiTestDriver d;
  ASSERT_TRUE(d.app->openSession(dir));
  d.waitForClouds();
  topView(d);
  d.app->state().crop.active = true;
  d.app->state().crop.selected_scan_only = true;
  // Over the floors of scans 0, 1 and 2 (x in [1.2, 2.8]): without a selected scan nothing is taken.
  const PixelBox b = pixelsOf(d, 1.2, -1.5, 2.8, -0.5);
  drag(d, ImVec2(float(b.x0), float(b.y0)), ImVec2(float(b.x1), float(b.y1)));
  EXPECT_EQ(d.app->state().crop.selected_points, 0u);
  EXPECT_NE(d.app->state().crop.status.find("no scan selected"), std::string::npos);
  d.app->state().selected_scan = 2;
  drag(d, ImVec2(float(b.x0), float(b.y0)), ImVec2(float(b.x1), float(b.y1)));
  ASSERT_TRUE(d.app->cropTool().selection());
  ASSERT_EQ(d.app->cropTool().selection()->deletions.size(), 1u);
  EXPECT_EQ(d.app->cropTool().selection()->deletions[0].scan, 2);
  // Every scan: all three.
  d.app->state().crop.selected_scan_only = false;
  drag(d, ImVec2(float(b.x0), float(b.y0)), ImVec2(float(b.x1), float(b.y1)));
  ASSERT_TRUE(d.app->cropTool().selection());
  EXPECT_EQ(d.app->cropTool().selection()->deletions.size(), 3u);
  d.key(GLFW_KEY_DELETE);
  d.frames(2);
  ASSERT_EQ(d.app->session().point_deletions.size(), 3u);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(d.app->session().point_deletions[i].scan, i);
}

TEST(CropTool, PolygonSelectsOnlyInsideItsOutline) {
  const auto dir = test::freshTempDir("gui_crop_polygon");
  test::makeGuiTestSession(dir, 4, 0);
  GuiTestDriver d(test::guiTestPipeline(), test::ClickScroll::IntoPanel);
  ASSERT_TRUE(d.app->openSession(dir));
  d.waitForClouds();
  d.app->state().point_size = 3.f;
  topView(d);
  ASSERT_TRUE(d.click("header/crop"));
  d.key(GLFW_KEY_C);
  ASSERT_TRUE(d.click("crop/polygon"));
  ASSERT_TRUE(d.app->state().crop.polygon);
  // A triangle over the lower-left half of the floor rectangle: corners (x0, y0), (x1, y0), (x0, y1).
  const auto at = [&](double x, double y) {
    const PixelBox p = pixelsOf(d, x, y, x, y);
    return ImVec2(float(p.x0), float(p.y0));
  };
  const std::size_t lower_left = countPixels(d, pixelsOf(d, kX0 + 0.05, kY0 + 0.05, kX0 + 0.35, kY0 + 0.35));
  const std::size_t upper_right = countPixels(d, pixelsOf(d, kX1 - 0.35, kY1 - 0.35, kX1 - 0.05, kY1 - 0.05));
  ASSERT_GT(lower_left, 10u);
  ASSERT_GT(upper_right, 10u);
  d.clickAt(at(kX0, kY0));
  d.clickAt(at(kX1, kY0));
  d.clickAt(at(kX0, kY1));
  EXPECT_EQ(d.app->state().crop.polygon_vertices, 3u);
  EXPECT_EQ(d.app->state().crop.selected_points, 0u);
  d.key(GLFW_KEY_ENTER);  // closes it: the points inside are selected
  d.frames(2);
  ASSERT_TRUE(d.app->cropTool().selection());
  EXPECT_GT(d.app->state().crop.selected_points, 10u);
  ASSERT_EQ(d.app->cropTool().selection()->deletions.size(), 1u);
  EXPECT_EQ(d.app->cropTool().selection()->deletions[0].outline.size(), 3u);
  ASSERT_TRUE(d.click("crop/delete"));
  d.frames(3);
  ASSERT_EQ(d.app->session().point_deletions.size(), 1u);
  EXPECT_EQ(countPixels(d, pixelsOf(d, kX0 + 0.05, kY0 + 0.05, kX0 + 0.35, kY0 + 0.35)), 0u);  // inside: gone
  EXPECT_EQ(countPixels(d, pixelsOf(d, kX1 - 0.35, kY1 - 0.35, kX1 - 0.05, kY1 - 0.05)), upper_right);  // outside: kept
}

// World points of scan `id` as the steps read it (crop edits taken out) near the x = 2 id + 3 wall
// in y (-1.4, -0.6), above or below `height`.
struct WallCount {
  std::size_t above = 0, below = 0;
};
WallCount wallPoints(const session::Session& s, session::ScanId id, double height, bool with_deletions = true) {
  const session::Scan& scan = *s.findScan(id);
  const geometry::PointCloud cloud =
      with_deletions ? session::readScanCloud(s, scan) : io::readPointCloud(s.resolve(scan.file));
  WallCount n;
  for (const auto& p : cloud.points) {
    const Eigen::Vector3d w = *scan.bestPose() * p;
    if (std::abs(w.x() - (2.0 * id + 3.0)) > 0.01 || w.y() < -1.4 || w.y() > -0.6) continue;
    (w.z() > height ? n.above : n.below) += 1;
  }
  return n;
}

// The crop-depth bug: in the top view a box over scan 0's x = 3 wall selects the wall up to the
// ceiling cut (1.7 m: the highest pose 0.5 m plus the 1.2 m cut); its depth span then reached
// 0.15 m above the cut and deleted wall points the view never drew. The crop takes only what the
// operator could see: nothing above the cut goes.
TEST(CropTool, TheCropKeepsThePointsAboveTheCeilingCut) {
  const auto dir = test::freshTempDir("gui_crop_ceiling");
  test::makeGuiTestSession(dir, 4, 0);
  GuiTestDriver d;
  ASSERT_TRUE(d.app->openSession(dir));
  d.waitForClouds();
  d.app->state().clip_above_track = 1.2f;
  topView(d);
  const double cut = 1.7 + 1e-4;  // the cut in float, and the wall's rows at 0.05 m in float
  const WallCount raw = wallPoints(d.app->session(), 0, cut, false);
  ASSERT_GT(raw.above, 10u) << "wall rows above the cut (1.75 to 1.95 m)";
  ASSERT_GT(raw.below, 100u);
  d.app->state().crop.active = true;
  const PixelBox b = pixelsOf(d, 2.8, -1.5, 3.2, -0.5);
  drag(d, ImVec2(float(b.x0), float(b.y0)), ImVec2(float(b.x1), float(b.y1)));
  ASSERT_TRUE(d.app->cropTool().selection()) << d.app->state().crop.status;
  d.key(GLFW_KEY_DELETE);
  d.frames(2);
  const auto deletions = session::deletionsOf(d.app->session(), 0);
  ASSERT_EQ(deletions.size(), 1u);
  ASSERT_TRUE(deletions[0]->ceiling.has_value());
  // In scan 0's frame (0.5 m up): z + 0.5 <= 1.7.
  EXPECT_TRUE(deletions[0]->ceiling->isApprox(Eigen::Vector4d(0, 0, 1, 0.5 - 1.7), 1e-6)) << deletions[0]->ceiling->transpose();
  // The wall below the cut is gone, every point above it stays.
  const WallCount after = wallPoints(d.app->session(), 0, cut);
  EXPECT_EQ(after.below, 0u);
  EXPECT_EQ(after.above, raw.above);
  // Without the cut the same volume would have taken some of them (what the test guards).
  session::PointDeletion uncut = *deletions[0];
  uncut.ceiling.reset();
  const session::Scan& scan0 = *d.app->session().findScan(0);
  std::size_t taken_above = 0;
  for (const auto& p : io::readPointCloud(d.app->session().resolve(scan0.file)).points) {
    taken_above += (*scan0.bestPose() * p).z() > cut && uncut.contains(p);
  }
  EXPECT_GT(taken_above, 0u);
  // The cut lowered to nothing: the wall's top rows are drawn again over it (pixels in the top
  // view where the wall stands), and the operator sees they were kept.
  d.app->state().clip_above_track = 0.f;
  d.frames(3);
  EXPECT_GT(countPixels(d, pixelsOf(d, 2.95, -1.4, 3.05, -0.6)), 0u);
}

// Hidden scans and an isolated scan are not drawn, so a box over them deletes none of their points.
TEST(CropTool, HiddenAndIsolatedScansLimitTheCrop) {
  const auto dir = test::freshTempDir("gui_crop_visibility");
  test::makeGuiTestSession(dir, 4, 0);
  GuiTestDriver d;
  ASSERT_TRUE(d.app->openSession(dir));
  d.waitForClouds();
  topView(d);
  d.app->state().crop.active = true;
  const auto sizes = [&] {
    std::vector<std::size_t> n;
    for (const auto& scan : d.app->session().scans) n.push_back(session::readScanCloud(d.app->session(), scan).size());
    return n;
  };
  const std::vector<std::size_t> full = sizes();
  // Over the floors of scans 0, 1 and 2 (x in [1.2, 2.8]) with scan 2 hidden: scans 0 and 1 only.
  const PixelBox b = pixelsOf(d, 1.2, -1.5, 2.8, -0.5);
  d.app->state().scan_visibility.setShown(2, false);
  d.frames(2);
  drag(d, ImVec2(float(b.x0), float(b.y0)), ImVec2(float(b.x1), float(b.y1)));
  ASSERT_TRUE(d.app->cropTool().selection());
  ASSERT_EQ(d.app->cropTool().selection()->deletions.size(), 2u);
  d.key(GLFW_KEY_DELETE);
  d.frames(2);
  std::vector<std::size_t> now = sizes();
  EXPECT_LT(now[0], full[0]);
  EXPECT_LT(now[1], full[1]);
  EXPECT_EQ(now[2], full[2]);
  EXPECT_EQ(now[3], full[3]);
  // Scan 2 isolated: the same box now takes its floor, and no more of the others'.
  d.app->state().scan_visibility.isolate(d.app->session(), 2);
  d.frames(2);
  const std::vector<std::size_t> before_isolated = sizes();
  drag(d, ImVec2(float(b.x0), float(b.y0)), ImVec2(float(b.x1), float(b.y1)));
  ASSERT_TRUE(d.app->cropTool().selection());
  ASSERT_EQ(d.app->cropTool().selection()->deletions.size(), 1u);
  EXPECT_EQ(d.app->cropTool().selection()->deletions[0].scan, 2);
  d.key(GLFW_KEY_DELETE);
  d.frames(2);
  now = sizes();
  EXPECT_EQ(now[0], before_isolated[0]);
  EXPECT_EQ(now[1], before_isolated[1]);
  EXPECT_LT(now[2], full[2]);
  EXPECT_EQ(now[3], full[3]);
  EXPECT_EQ(d.app->session().point_deletions.size(), 3u);
}

// A scan drawn somewhere else than at its best pose (as the loop workbench draws its source scan
// at the loop's nudged measurement): the volume is made in the scan's frame from where the view
// drew it, so it takes the points the operator saw in the box. (The workbench's scene does not
// offer the Crop tool yet; this is the selection itself.)
TEST(CropSelection, TheVolumeFollowsTheScanWhereItIsDrawn) {
  const auto dir = test::freshTempDir("gui_crop_drawn_pose");
  const session::Session s = test::makeGuiTestSession(dir, 1, 0);  // scan 0 at (0, 0, 0.5)
  const geometry::PointCloud raw = io::readPointCloud(s.resolve(s.scans[0].file));
  auto points = std::make_shared<DisplayPoints>();
  for (const auto& p : raw.points) points->emplace_back(float(p.x()), float(p.y()), float(p.z()), 0.f);
  Scene scene;
  PointLayer layer;
  layer.key = 0;
  layer.pick_id = encodePick(PickKind::Scan, 0);
  layer.points = points;
  session::Pose3 drawn = *s.scans[0].bestPose();
  drawn.translation().x() += 1.0;  // drawn 1 m further along x
  layer.model = drawn.matrix().cast<float>();
  scene.points.push_back(layer);
  OrbitCamera camera;
  camera.topView();
  camera.target = Eigen::Vector3f(1.f, 0.f, 0.f);
  camera.distance = 12.f;
  const int w = 800, h = 600;
  // World x in [0.2, 0.8] as drawn is the scan's own x in [-0.8, -0.2] (at its pose: [0.2, 0.8]).
  const Eigen::Vector2f a = worldToPixels(camera, w, h, Eigen::Vector3f(0.2f, -1.5f, 0.f));
  const Eigen::Vector2f b = worldToPixels(camera, w, h, Eigen::Vector3f(0.8f, -0.5f, 0.f));
  const CropSelection selection = selectInBox(s, scene, camera, w, h, a, b, std::nullopt);
  ASSERT_EQ(selection.deletions.size(), 1u);
  ASSERT_GT(selection.points, 10u);
  const auto floorIn = [&](double x0, double x1, const session::PointDeletion* d) {
    std::size_t n = 0;
    for (const auto& p : raw.points) {
      n += p.z() == -0.5 && p.x() > x0 && p.x() < x1 && p.y() > -1.4 && p.y() < -0.6 && (!d || d->contains(p));
    }
    return n;
  };
  const session::PointDeletion& d = selection.deletions[0];
  ASSERT_GT(floorIn(-0.7, -0.3, nullptr), 10u);
  EXPECT_EQ(floorIn(-0.7, -0.3, &d), floorIn(-0.7, -0.3, nullptr));  // where it was drawn in the box: all taken
  EXPECT_EQ(floorIn(0.3, 0.7, &d), 0u);                             // where its pose would put the box: none
}

// The screenshot of screenshots/crop.png over the demo garage (skipped unless asked for).
TEST(CropTool, DemoScreenshot) {
  const char* session = std::getenv("MAPSTATION_CROP_SESSION");
  const char* png = std::getenv("MAPSTATION_CROP_SCREENSHOT");
  if (!session || !png) GTEST_SKIP() << "set MAPSTATION_CROP_SESSION (a copy of demo-out/garage) and MAPSTATION_CROP_SCREENSHOT";
  GuiTestDriver d(test::guiTestPipeline(), test::ClickScroll::IntoPanel);
  ASSERT_TRUE(d.app->openSession(session));
  d.waitForClouds(600.0);
  topView(d);
  ASSERT_TRUE(d.click("header/crop"));
  d.key(GLFW_KEY_C);
  const auto w = d.context->width(), h = d.context->height();
  const float cx = 0.5f * (400.f + w), cy = 0.5f * (h - GuiTestDriver::kLogHeight);
  // A first box deleted (the hole), a second one selected (highlighted).
  drag(d, ImVec2(cx - 170.f, cy - 60.f), ImVec2(cx - 70.f, cy + 40.f));
  ASSERT_GT(d.app->state().crop.selected_points, 0u);
  d.key(GLFW_KEY_DELETE);
  d.frames(3);
  ASSERT_EQ(d.app->session().point_deletions.empty(), false);
  drag(d, ImVec2(cx + 40.f, cy - 50.f), ImVec2(cx + 150.f, cy + 60.f));
  ASSERT_GT(d.app->state().crop.selected_points, 0u);
  d.scrollTo("crop/delete");  // the Crop section in view
  d.frames(6);
  d.captureWindow(png);
  EXPECT_TRUE(std::filesystem::exists(png));
}

}  // namespace
}  // namespace mapstation::gui
