// The Export panel driven through the GUI test driver: each part exported through the panel and
// the file dialog gives the same bytes as `mapstation export` on the same session; parts the
// session lacks are disabled with the reason; a failing export names the file in the log; no
// export marks the session changed.
#include <gtest/gtest.h>
#include <imgui.h>

#include <chrono>
#include <fstream>
#include <thread>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include "gui_test_driver.hpp"
#include "gui_test_session.hpp"
#include "mapstation/geometry/occupancy_grid.hpp"
#include "mapstation/io/grid_map_io.hpp"
#include "mapstation/io/point_cloud_io.hpp"
#include "run_mapstation.hpp"
#include "test_data.hpp"

namespace mapstation::gui {
namespace {

namespace fs = std::filesystem;
using Driver = test::GuiTestDriver;

Driver makeDriver() { return Driver(test::guiTestPipeline(), test::ClickScroll::IntoPanel); }

using test::typeInto;

void openExportSection(Driver& d) {
  if (!d.has("export/map")) d.click("export/header");
  d.frames(1);
}

void waitForExport(Driver& d, double timeout_s = 60.0) {
  const auto t0 = std::chrono::steady_clock::now();
  d.frames(2);
  while (d.app->exporter().running() &&
         std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() < timeout_s) {
    d.frame();
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  d.frames(3);
}

// Export `part` ("map", "poses", "grid", "plan") through the panel: its button, then the dialog
// navigated to `folder` by typing it, the name typed, Save.
void exportThroughDialog(Driver& d, const std::string& part, const fs::path& folder, const std::string& name) {
  openExportSection(d);
  ASSERT_TRUE(d.click("export/" + part));
  ASSERT_TRUE(d.app->state().file_dialog.open) << "the " << part << " button opened no dialog";
  typeInto(d, "filedialog/path", folder.string(), /*enter=*/true);
  ASSERT_EQ(d.app->state().file_dialog.folder, folder) << d.app->state().file_dialog.error;
  typeInto(d, "filedialog/name", name);
  ASSERT_EQ(d.app->state().file_dialog.name, name);
  ASSERT_TRUE(d.click("filedialog/ok"));
  EXPECT_FALSE(d.app->state().file_dialog.open) << d.app->state().file_dialog.error;
  waitForExport(d);
}

std::string bytes(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

bool logHas(const PanelState& state, const std::string& text, LogLevel level) {
  for (const auto& line : state.log) {
    if (line.level == level && line.text.find(text) != std::string::npos) return true;
  }
  return false;
}

std::string logText(const PanelState& state) {
  std::string all;
  for (const auto& line : state.log) all += line.text + "\n";
  return all;
}

TEST(ExportPanel, MapAndPosesThroughTheDialogEqualTheCliExport) {
  const auto dir = test::freshTempDir("export_panel_map");
  const auto session_dir = dir / "session";
  test::makeGuiTestSession(session_dir, 4, 0);
  const auto out = dir / "gui-out";
  fs::create_directories(out);
  Driver d = makeDriver();
  ASSERT_TRUE(d.app->openSession(session_dir));
  d.waitForClouds();

  exportThroughDialog(d, "map", out, "map.pcd");
  ASSERT_TRUE(fs::exists(out / "map.pcd")) << logText(d.app->state());
  EXPECT_TRUE(logHas(d.app->state(), "exported the map: wrote " + (out / "map.pcd").string(), LogLevel::Info)) << logText(d.app->state());
  // It ran as a background job that reported its progress (scan by scan).
  EXPECT_EQ(d.app->exporter().progress().name, "exporting the map");
  EXPECT_GT(d.app->exporter().progress().reports, 0u);

  // The session has odometry poses only: refined (the default set) is disabled, with the reason.
  openExportSection(d);
  EXPECT_EQ(d.app->state().export_ui.disabled["poses"], "no scan has refined poses yet");
  d.click("export/poses");
  EXPECT_FALSE(d.app->state().file_dialog.open) << "a disabled button opened the dialog";
  d.app->state().export_ui.pose_set = 1;  // odometry (the combo's second entry)
  d.frames(1);
  EXPECT_EQ(d.app->state().export_ui.disabled["poses"], "");
  exportThroughDialog(d, "poses", out, "odometry.txt");
  ASSERT_TRUE(fs::exists(out / "odometry.txt")) << logText(d.app->state());

  // Exporting changed nothing: no undo entry, nothing to save.
  EXPECT_TRUE(d.app->stack().isClean());
  EXPECT_FALSE(d.app->stack().canUndo());
  EXPECT_FALSE(d.app->hasUnsavedChanges());

  const auto cli = dir / "cli-out";
  fs::create_directories(cli);
  const auto map_run = test::runMapstation({"export", session_dir.string(), "--map", (cli / "map.pcd").string()});
  ASSERT_EQ(map_run.exit_code, 0) << map_run.err;
  const auto pose_run = test::runMapstation(
      {"export", session_dir.string(), "--poses", "odometry", "--format", "tum", "-o", (cli / "odometry.txt").string()});
  ASSERT_EQ(pose_run.exit_code, 0) << pose_run.err;
  EXPECT_EQ(bytes(out / "map.pcd"), bytes(cli / "map.pcd")) << "the GUI's map differs from mapstation export's";
  EXPECT_EQ(bytes(out / "odometry.txt"), bytes(cli / "odometry.txt"));
  EXPECT_GT(io::readPointCloud(out / "map.pcd").size(), 100u);
  // The CLI's line is the one the GUI logged (the same call words it).
  EXPECT_NE(map_run.out.find(": "), std::string::npos);
  EXPECT_TRUE(logHas(d.app->state(), map_run.out.substr(map_run.out.find(": ") + 2, map_run.out.size() - map_run.out.find(": ") - 3),
                     LogLevel::Info))
      << map_run.out << "\n" << logText(d.app->state());
}

TEST(ExportPanel, LasAndLazMapsEqualTheCliExport) {
  const auto dir = test::freshTempDir("export_panel_laz");
  const auto session_dir = dir / "session";
  test::makeGuiTestSession(session_dir, 3, 0);
  Driver d = makeDriver();
  ASSERT_TRUE(d.app->openSession(session_dir));
  d.waitForClouds();
  for (const std::string ext : {".las", ".laz"}) {
    const auto& formats = pipeline::exportExtensions(pipeline::ExportPart::Map);
    d.app->state().export_ui.map_format = static_cast<int>(std::find(formats.begin(), formats.end(), ext) - formats.begin());
    d.app->state().export_ui.voxel = 0.2;
    exportThroughDialog(d, "map", dir, "map" + ext);
    ASSERT_TRUE(fs::exists(dir / ("map" + ext))) << logText(d.app->state());
    const auto run = test::runMapstation(
        {"export", session_dir.string(), "--map", (dir / ("cli" + ext)).string(), "--voxel", "0.2"});
    ASSERT_EQ(run.exit_code, 0) << run.err;
    EXPECT_EQ(bytes(dir / ("map" + ext)), bytes(dir / ("cli" + ext))) << ext;
  }
  EXPECT_FALSE(d.app->hasUnsavedChanges());
}

// Three scans in an 8 x 5 m room (map.yaml) with a quick plan setting, as the step view tests.
fs::path roomSession(const fs::path& dir) {
  test::makeGuiTestSession(dir, 3, 0, [&dir](session::Session& s) {
    test::addRoomGridAndQuickPlan(dir, s);
  });
  return dir;
}

TEST(ExportPanel, GridPlanAndRobotPathEqualTheCliExport) {
  const auto dir = test::freshTempDir("export_panel_plan");
  const auto session_dir = roomSession(dir / "session");
  Driver d = makeDriver();
  ASSERT_TRUE(d.app->openSession(session_dir));
  d.waitForClouds();
  openExportSection(d);
  EXPECT_EQ(d.app->state().export_ui.disabled["grid"], "");
  EXPECT_EQ(d.app->state().export_ui.disabled["plan"], "the session has no plan yet (run the plan step)");
  d.click("export/plan");
  EXPECT_FALSE(d.app->state().file_dialog.open);

  d.openSection("plan");
  d.click("plan/run");
  d.waitForJob();
  ASSERT_FALSE(d.app->session().plan.empty()) << logText(d.app->state());
  // The plan is in memory only: its export is what the session holds, before any save.
  openExportSection(d);
  EXPECT_EQ(d.app->state().export_ui.disabled["plan"], "");
  exportThroughDialog(d, "plan", dir, "unsaved-plan.csv");
  ASSERT_TRUE(fs::exists(dir / "unsaved-plan.csv")) << logText(d.app->state());
  d.key(GLFW_KEY_S, /*ctrl=*/true);
  ASSERT_TRUE(d.app->stack().isClean());

  struct Case {
    int plan_format;  // -1: the grid
    std::string name, flag;
  };
  // The same names in two folders (the grid's YAML names its image).
  const auto gui = dir / "gui", cli = dir / "cli";
  fs::create_directories(gui);
  fs::create_directories(cli);
  for (const Case& c : {Case{-1, "grid.yaml", "--grid"}, Case{0, "plan.csv", "--plan"},
                        Case{1, "plan.json", "--plan-report"}, Case{3, "robot.yaml", "--robot-path"},
                        Case{4, "robot.csv", "--robot-path"}, Case{2, "plan.png", "--plan-image"}}) {
    if (c.plan_format >= 0) d.app->state().export_ui.plan_format = c.plan_format;
    exportThroughDialog(d, c.plan_format < 0 ? "grid" : "plan", gui, c.name);
    ASSERT_TRUE(fs::exists(gui / c.name)) << c.name << "\n" << logText(d.app->state());
    const auto run = test::runMapstation({"export", session_dir.string(), c.flag, (cli / c.name).string()});
    ASSERT_EQ(run.exit_code, 0) << c.flag << ": " << run.err;
    EXPECT_EQ(bytes(gui / c.name), bytes(cli / c.name)) << c.name;
  }
  EXPECT_EQ(bytes(dir / "unsaved-plan.csv"), bytes(cli / "plan.csv"));
  // The grid's image went beside its YAML under the YAML's name.
  EXPECT_EQ(bytes(gui / "grid.pgm"), bytes(cli / "grid.pgm"));
  EXPECT_NE(bytes(gui / "grid.yaml").find("image: grid.pgm"), std::string::npos);
  // The grid with a PNG image instead: the same cells when read back.
  d.app->state().export_ui.grid_image = 2;
  exportThroughDialog(d, "grid", gui, "grid-png.yaml");
  const auto png_run = test::runMapstation(
      {"export", session_dir.string(), "--grid", (cli / "grid-png.yaml").string(), "--grid-image", "png"});
  ASSERT_EQ(png_run.exit_code, 0) << png_run.err;
  EXPECT_EQ(bytes(gui / "grid-png.yaml"), bytes(cli / "grid-png.yaml"));
  EXPECT_EQ(bytes(gui / "grid-png.png"), bytes(cli / "grid-png.png"));
  EXPECT_NE(bytes(gui / "grid-png.yaml").find("image: grid-png.png"), std::string::npos);
  EXPECT_EQ(io::readGridMap(gui / "grid-png.yaml").cells, io::readGridMap(gui / "grid.yaml").cells);
  EXPECT_NE(bytes(gui / "robot.yaml").find("poses:"), std::string::npos);
  EXPECT_EQ(bytes(gui / "plan.png").substr(1, 3), "PNG");
  EXPECT_FALSE(d.app->hasUnsavedChanges());
}

TEST(ExportPanel, AFailingExportNamesTheFileInTheLog) {
  const auto dir = test::freshTempDir("export_panel_error");
  const auto session_dir = dir / "session";
  const session::Session s = test::makeGuiTestSession(session_dir, 3, 0);
  Driver d = makeDriver();
  ASSERT_TRUE(d.app->openSession(session_dir));
  d.waitForClouds();
  // A scan file broken after the session was opened: the merged map cannot be read.
  const fs::path broken = session_dir / s.scans[1].file;
  { std::ofstream(broken, std::ios::trunc) << "not a point cloud"; }
  exportThroughDialog(d, "map", dir, "map.ply");
  EXPECT_FALSE(fs::exists(dir / "map.ply"));
  EXPECT_TRUE(logHas(d.app->state(), "export of the map failed", LogLevel::Error)) << logText(d.app->state());
  EXPECT_TRUE(logHas(d.app->state(), broken.filename().string(), LogLevel::Error)) << logText(d.app->state());
  EXPECT_FALSE(d.app->hasUnsavedChanges());
}

}  // namespace
}  // namespace mapstation::gui
