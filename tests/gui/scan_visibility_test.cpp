// Per-scan show / hide / isolate (#18) through the GUI test driver: the scan list's toggles take a
// scan's pixels out of the 3D picture, "only" leaves one scan's, "show all" brings every pixel
// back; none of it is a session edit (no undo entry, session.json unchanged) and the merged map
// (export) and the flatten step still use every scan.
#include <gtest/gtest.h>
#include <imgui.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include "gui_test_driver.hpp"
#include "mapstation/gui/map_editor.hpp"  // worldToPixels
#include "mapstation/io/point_cloud_io.hpp"
#include "mapstation/pipeline/map_export.hpp"
#include "test_data.hpp"

namespace mapstation::gui {
namespace {

using Driver = test::GuiTestDriver;
constexpr int kScans = 3;

// Three scans 6 m apart along x, each a 2 x 2 m floor patch (5 cm apart) in its own frame, and two
// walls so the flatten step has obstacles.
session::Session makeSession(const std::filesystem::path& folder) {
  std::filesystem::create_directories(folder / "scans");
  session::Session s;
  s.name = "visibility test";
  for (int i = 0; i < kScans; ++i) {
    geometry::PointCloud cloud;
    for (int a = 0; a <= 40; ++a) {
      for (int b = 0; b <= 40; ++b) cloud.points.emplace_back(-1.0 + 0.05 * a, -1.0 + 0.05 * b, -0.5);
      for (int h = 0; h <= 10; ++h) cloud.points.emplace_back(-1.0 + 0.05 * a, 1.0, -0.5 + 0.1 * h);
    }
    const std::string file = "scans/scan_" + std::to_string(i) + ".pcd";
    io::writePointCloud(folder / file, cloud);
    session::Scan scan;
    scan.id = i;
    scan.file = file;
    scan.t_begin = 0.1 * i;
    scan.t_end = 0.1 * i + 0.1;
    session::Pose3 pose = session::Pose3::Identity();
    pose.translation() = Eigen::Vector3d(6.0 * i, 0.0, 0.5);
    scan.odometry = pose;
    s.scans.push_back(scan);
  }
  session::saveSession(s, folder);
  return session::loadSession(folder);
}

// Pixels of the 3D picture showing scan `id`'s points, counted in the id buffer over the square
// its patch covers on the screen (the trajectory line crossing it is not the scan's).
int scanPixels(const Driver& d, int id) {
  const Eigen::Vector3f lo(6.f * id - 1.f, -1.f, 0.f), hi(6.f * id + 1.f, 1.f, 0.f);
  const int w = d.context->width(), h = d.context->height();
  const Eigen::Vector2f a = worldToPixels(d.app->camera(), w, h, lo), b = worldToPixels(d.app->camera(), w, h, hi);
  int n = 0;
  for (int y = static_cast<int>(std::min(a.y(), b.y())) - 3; y <= static_cast<int>(std::max(a.y(), b.y())) + 3; ++y) {
    for (int x = static_cast<int>(std::min(a.x(), b.x())) - 3; x <= static_cast<int>(std::max(a.x(), b.x())) + 3; ++x) {
      const Pick p = d.app->renderer().pick(x, y);
      n += p.kind == PickKind::Scan && p.id == id;
    }
  }
  return n;
}

std::array<int, kScans> allScanPixels(const Driver& d) {
  std::array<int, kScans> n{};
  for (int i = 0; i < kScans; ++i) n[static_cast<std::size_t>(i)] = scanPixels(d, i);
  return n;
}

std::string fileText(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Open, clouds loaded, top view, the scan list open.
void openWithScanList(Driver& d, const std::filesystem::path& dir) {
  makeSession(dir);
  ASSERT_TRUE(d.app->openSession(dir));
  d.waitForClouds();
  d.tap(GLFW_KEY_T);
  d.frames(2);
  ASSERT_TRUE(d.click("session/scans"));
  ASSERT_TRUE(d.has("session/scan/1/shown"));
}

TEST(ScanVisibility, HideIsolateAndShowAllChangeThePixels) {
  Driver d(test::guiTestPipeline(), test::ClickScroll::IntoPanel);
  const auto dir = test::freshTempDir("scan_visibility_pixels");
  openWithScanList(d, dir);
  const auto all = allScanPixels(d);
  for (int n : all) ASSERT_GT(n, 200) << "every patch is drawn at first";
  const auto revisions = d.app->session().revisions;

  // Hide scan 1: its pixels go, the others stay exactly as they were.
  ASSERT_TRUE(d.click("session/scan/1/shown"));
  d.frames(2);
  EXPECT_FALSE(d.app->state().scan_visibility.shown(1));
  auto now = allScanPixels(d);
  EXPECT_EQ(now[1], 0);
  EXPECT_EQ(now[0], all[0]);
  EXPECT_EQ(now[2], all[2]);
  EXPECT_EQ(d.app->lastFrame().points_total, 2 * d.app->clouds().get(0)->size());
  // ... and shows again.
  ASSERT_TRUE(d.click("session/scan/1/shown"));
  d.frames(2);
  EXPECT_EQ(allScanPixels(d), all);

  // Isolate scan 2: only its pixels remain.
  ASSERT_TRUE(d.click("session/scan/2/isolate"));
  d.frames(2);
  now = allScanPixels(d);
  EXPECT_EQ(now[0], 0);
  EXPECT_EQ(now[1], 0);
  EXPECT_EQ(now[2], all[2]);
  EXPECT_TRUE(d.app->state().scan_visibility.isolated(d.app->session(), 2));
  // The window at this point, to look at the scan list (MAPSTATION_SCAN_VISIBILITY_SCREENSHOT=<png>).
  if (const char* shot = std::getenv("MAPSTATION_SCAN_VISIBILITY_SCREENSHOT")) d.captureWindow(shot);

  // Show all restores every pixel.
  ASSERT_TRUE(d.click("session/scans/show_all"));
  d.frames(2);
  EXPECT_EQ(allScanPixels(d), all);
  EXPECT_TRUE(d.app->state().scan_visibility.hidden.empty());

  // A display setting: no session edit, nothing to undo, the session clean.
  const auto& r = d.app->session().revisions;
  EXPECT_EQ(r.scans, revisions.scans);
  EXPECT_EQ(r.poses, revisions.poses);
  EXPECT_FALSE(d.app->stack().canUndo());
  EXPECT_TRUE(d.app->stack().isClean());
}

TEST(ScanVisibility, IsNotSavedAndExportAndFlattenUseEveryScan) {
  Driver d(test::guiTestPipeline(), test::ClickScroll::IntoPanel);
  const auto dir = test::freshTempDir("scan_visibility_output");
  openWithScanList(d, dir);
  pipeline::Progress progress;
  pipeline::MapExportReport all_report;
  const geometry::PointCloud all_map = pipeline::buildMergedMap(d.app->session(), {}, progress, &all_report);
  // The flatten step with every scan shown, its grid, then undone.
  ASSERT_EQ(d.app->jobs().start("flatten", d.app->session()), "");
  d.waitForJob();
  ASSERT_TRUE(d.app->session().grid_data) << "the flatten step made no grid";
  const auto grid_all = d.app->session().grid_data->grid;
  d.tap(GLFW_KEY_Z, /*ctrl=*/true);
  ASSERT_FALSE(d.app->stack().canUndo());

  // Isolate scan 0 (two of three hidden), then save, export and flatten again.
  ASSERT_TRUE(d.click("session/scan/0/isolate"));
  d.frames(2);
  ASSERT_EQ(d.app->state().scan_visibility.hiddenCount(d.app->session()), 2u);
  EXPECT_TRUE(d.has("session/scans/hidden_count"));
  const std::string saved_before = fileText(dir / "session.json");
  d.tap(GLFW_KEY_S, /*ctrl=*/true);
  d.frames(1);
  const std::string saved_after = fileText(dir / "session.json");
  EXPECT_EQ(saved_after.find("hidden"), std::string::npos);
  EXPECT_EQ(session::loadSession(dir).scans.size(), static_cast<std::size_t>(kScans));
  EXPECT_EQ(saved_after, saved_before) << "hiding scans must not change what is saved";

  pipeline::MapExportReport report;
  const geometry::PointCloud map = pipeline::buildMergedMap(d.app->session(), {}, progress, &report);
  EXPECT_EQ(report.scans, all_report.scans);
  EXPECT_EQ(map.size(), all_map.size());

  ASSERT_EQ(d.app->jobs().start("flatten", d.app->session()), "");
  d.waitForJob();
  ASSERT_TRUE(d.app->session().grid_data);
  const auto& grid = d.app->session().grid_data->grid;
  EXPECT_EQ(grid.width, grid_all.width);
  EXPECT_EQ(grid.height, grid_all.height);
  EXPECT_EQ(grid.cells, grid_all.cells) << "the flatten step must use the hidden scans too";
}

TEST(ScanVisibility, OpeningASessionShowsEveryScan) {
  Driver d(test::guiTestPipeline(), test::ClickScroll::IntoPanel);
  const auto dir = test::freshTempDir("scan_visibility_reopen");
  openWithScanList(d, dir);
  ASSERT_TRUE(d.click("session/scan/1/shown"));
  ASSERT_FALSE(d.app->state().scan_visibility.hidden.empty());
  ASSERT_TRUE(d.app->openSession(dir));
  EXPECT_TRUE(d.app->state().scan_visibility.hidden.empty());
}

}  // namespace
}  // namespace mapstation::gui
