// Overlays, legend, stale plan, backup prompt and recovery (#18), driven through the headless GUI
// (OSMesa, synthetic ImGui input): the overlay toggles add and remove their pixels, the grid view
// shows the grid alone and the plan view the path over it, every colouring shows its legend, a plan
// crossed by a painted obstacle is marked stale with its collisions, a corrupt session.json offers
// its backup, and a recovered autosave is an unsaved change that Undo takes back.
#include <gtest/gtest.h>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>  // key numbers

#include <array>
#include <cstdlib>
#include <fstream>

#include "legend.hpp"
#include "map_editor_test_driver.hpp"
#include "mapstation/gui/renderer.hpp"
#include "mapstation/gui/screenshot.hpp"
#include "mapstation/session/autosave.hpp"
#include "mapstation/session/plan_staleness.hpp"
#include "window_pixels.hpp"

namespace mapstation::gui {
namespace {

using namespace map_editor_test;
namespace fs = std::filesystem;

constexpr int kW = test::GuiTestDriver::kWidth, kH = test::GuiTestDriver::kHeight;

// The grid editor tests' session (16 x 12 m grid, a wall along y = -4, two proposed loops) with a
// plan along y = 2 m from x = -2 to 10 m, recorded as made from that grid.
fs::path plannedSession(const std::string& name) {
  const auto dir = test::freshTempDir(name);
  test::makeGuiTestSession(dir, 4, 2, [&dir](session::Session& s) {
    geometry::OccupancyGrid grid(160, 120, 0.1, Occupancy::Free);
    grid.origin_x = -4.0;
    grid.origin_y = -6.0;
    for (int x = 0; x < grid.width; ++x) grid.at(x, 20) = Occupancy::Occupied;
    fs::create_directories(dir / "map");
    io::writeGridMap(dir / "map" / "grid.yaml", grid);
    s.grid_map = "map/grid.yaml";
    auto plan = std::make_shared<session::PlanData>();
    plan->csv = "x,y,t\n-2.0000,2.0000,0.000\n10.0000,2.0000,24.000\n10.0000,3.0000,27.000\n-2.0000,3.0000,51.000\n";
    plan->report = {{"collisions", 0},
                    {"options", {{"radius", 0.25}}},
                    {session::kPlanGridFingerprintKey, session::gridFingerprint(*session::readGridFiles(dir / "map" / "grid.yaml"))}};
    s.plan = "plan.csv";
    s.plan_data = plan;
  });
  return dir;
}

// A click-scrolling driver for the panels (View, Plan sections are far down).
struct PanelDriver : test::GuiTestDriver {
  PanelDriver() : GuiTestDriver(test::guiTestPipeline(), test::ClickScroll::IntoPanel) {}
  void open(const fs::path& dir, View view) {
    ASSERT_TRUE(app->openSession(dir));
    app->state().view = view;
    app->state().request_frame = true;
    waitForClouds();
    frames(3);
  }
  std::vector<std::uint8_t> view3d() { return app->renderer().readColor(); }
  std::vector<std::uint8_t> window() { return readWindowPixels(kW, kH, false); }
  void setView(View v) {
    app->state().view = v;
    app->state().request_frame = true;
    frames(3);
  }
};

// The window for screenshots/ ($MAPSTATION_OVERLAYS_SCREENSHOTS=folder; nothing otherwise).
void capture(test::GuiTestDriver& d, const std::string& file) {
  if (const char* dir = std::getenv("MAPSTATION_OVERLAYS_SCREENSHOTS")) d.captureWindow(std::string(dir) + "/" + file);
}

std::size_t countIn(const std::vector<std::uint8_t>& image, const std::array<float, 4>& box,
                    const std::function<bool(std::uint8_t, std::uint8_t, std::uint8_t)>& match) {
  std::size_t n = 0;
  for (int y = std::max(0, static_cast<int>(box[1])); y < std::min(kH, static_cast<int>(box[3])); ++y) {
    for (int x = std::max(0, static_cast<int>(box[0])); x < std::min(kW, static_cast<int>(box[2])); ++x) {
      const std::size_t i = (static_cast<std::size_t>(y) * kW + x) * 4;
      n += match(image[i], image[i + 1], image[i + 2]);
    }
  }
  return n;
}

TEST(GuiOverlays, EachToggleAddsAndRemovesItsPixelsInTheMapView) {
  const auto dir = plannedSession("overlays_toggles");
  PanelDriver d;
  d.open(dir, View::Map);
  ASSERT_TRUE(d.click("header/view"));
  d.frames(2);
  // Scan colours never hold a 0 or a 255 in all channels: white and the plan's orange are the
  // overlays' own.
  d.app->state().coloring = PointColoring::Scan;
  d.frames(3);
  const Rgba background = Scene().background;
  const auto on = d.view3d();
  EXPECT_GT(countColor(on, palette::kPlan), 50u);
  EXPECT_GT(countColor(on, palette::kTrajectory), 20u);
  EXPECT_EQ(countColor(on, palette::kProposedLoop), 0u);  // loop edges are off by default
  const std::size_t background_with_grid = countColor(on, background);

  ASSERT_TRUE(d.click("view/overlay/plan"));
  d.frames(2);
  EXPECT_FALSE(d.app->state().overlays.plan);
  EXPECT_EQ(countColor(d.view3d(), palette::kPlan), 0u);
  ASSERT_TRUE(d.click("view/overlay/trajectory"));
  d.frames(2);
  EXPECT_EQ(countColor(d.view3d(), palette::kTrajectory), 0u);
  ASSERT_TRUE(d.click("view/overlay/grid"));
  d.frames(2);
  EXPECT_FALSE(d.app->sceneCache().last().grid.has_value());
  EXPECT_GT(countColor(d.view3d(), background), background_with_grid + 1000);  // the grid quad is gone
  ASSERT_TRUE(d.click("view/overlay/loops"));
  d.frames(2);
  EXPECT_GT(countColor(d.view3d(), palette::kProposedLoop), 5u);

  // Remembered in the panel state: across a view switch and back, and a reopen of the session.
  d.setView(View::Graph);
  d.setView(View::Map);
  ASSERT_TRUE(d.app->openSession(dir));
  d.frames(3);
  const Overlays& o = d.app->state().overlays;
  EXPECT_FALSE(o.plan);
  EXPECT_FALSE(o.trajectory);
  EXPECT_FALSE(o.grid);
  EXPECT_TRUE(o.loop_edges);
  ASSERT_TRUE(d.click("view/overlay/plan"));
  d.frames(2);
  EXPECT_GT(countColor(d.view3d(), palette::kPlan), 50u);
}

TEST(GuiOverlays, TheGridViewShowsTheGridAloneAndThePlanViewThePathOverIt) {
  const auto dir = plannedSession("overlays_grid_vs_plan");
  PanelDriver d;
  d.open(dir, View::Grid);
  const auto grid = d.view3d();
  EXPECT_GT(countColor(grid, palette::kFree), 10000u);
  EXPECT_EQ(countColor(grid, palette::kPlan), 0u);
  d.setView(View::Plan);
  const auto plan = d.view3d();
  EXPECT_GT(countColor(plan, palette::kFree), 10000u);
  EXPECT_GT(countColor(plan, palette::kPlan), 100u);
  // The plan is the plan view's subject: the map view's overlay toggle does not hide it there.
  d.app->state().overlays.plan = false;
  d.frames(3);
  EXPECT_GT(countColor(d.view3d(), palette::kPlan), 100u);
  EXPECT_NE(grid, plan);
}

TEST(GuiOverlays, EveryColouringShowsItsScaleInTheCorner) {
  const auto dir = plannedSession("overlays_legend");
  PanelDriver d;
  d.open(dir, View::Map);
  d.frames(2);
  auto legendText = [&] { return legendFor(d.app->sceneCache().last(), d.app->state().view).text(); };
  const auto box = d.box("view/legend");
  ASSERT_GT(box[2] - box[0], 100.f);
  ASSERT_GT(box[3] - box[1], 30.f);
  // In the 3D view's corner, right of the panel and above the log.
  const auto& vp = d.app->state().map_viewport;
  EXPECT_GT(box[0], vp[0]);
  EXPECT_LE(box[3], vp[3]);
  EXPECT_GT(box[2], 0.8f * kW);
  // The colour bar: the ramp's blue and red ends are drawn in it.
  const auto window = d.window();
  auto blue = [](std::uint8_t r, std::uint8_t g, std::uint8_t b) { return b > 200 && r < 40 && g < 60; };
  auto red = [](std::uint8_t r, std::uint8_t g, std::uint8_t b) { return r > 200 && g < 60 && b < 40; };
  EXPECT_GT(countIn(window, box, blue), 20u);
  EXPECT_GT(countIn(window, box, red), 20u);
  const std::string height = legendText();
  EXPECT_EQ(height.rfind("height ", 0), 0u) << height;
  EXPECT_NE(height.find(" m;"), std::string::npos) << height;
  const Scene& scene = d.app->sceneCache().last();
  char range[64];
  std::snprintf(range, sizeof range, "%.2f .. %.2f", scene.height_range.x(), scene.height_range.y());
  EXPECT_NE(height.find(range), std::string::npos) << height;
  capture(d, "gui-legend-height.png");

  d.app->state().coloring = PointColoring::Intensity;
  d.frames(3);
  EXPECT_EQ(legendText().rfind("intensity 0.00 .. 100 sensor units", 0), 0u) << legendText();
  d.app->state().coloring = PointColoring::Correction;
  d.frames(3);
  EXPECT_EQ(legendText().rfind("correction size 0.00 .. ", 0), 0u) << legendText();
  d.app->state().coloring = PointColoring::Scan;
  d.frames(3);
  EXPECT_NE(legendText().find("scan 0"), std::string::npos) << legendText();
  // The first scan's swatch in the box: its colour is drawn there.
  const Rgba first = d.app->sceneCache().last().points.front().color;
  const auto scan_window = d.window();
  EXPECT_GT(countIn(scan_window, d.box("view/legend"),
                    [&](std::uint8_t r, std::uint8_t g, std::uint8_t b) { return r == first[0] && g == first[1] && b == first[2]; }),
            20u);
  d.setView(View::Grid);
  d.frames(2);
  EXPECT_EQ(legendText(), "free, occupied, unknown");
  d.setView(View::Plan);
  d.frames(2);
  EXPECT_NE(legendText().find("plan path"), std::string::npos) << legendText();
}

TEST(GuiOverlays, ScreenshotsDrawTheLegendToo) {
  const auto dir = plannedSession("overlays_screenshot_legend");
  const session::Session s = session::loadSession(dir);
  ScreenshotOptions options;
  options.width = 640;
  options.height = 400;
  pipeline::Progress progress;
  const auto map = writeSessionScreenshot(s, dir / "map.png", options, progress);
  EXPECT_EQ(map.legend.rfind("height ", 0), 0u) << map.legend;
  EXPECT_NE(map.summary().find("legend: height"), std::string::npos) << map.summary();
  options.view = View::Grid;
  EXPECT_EQ(writeSessionScreenshot(s, dir / "grid.png", options, progress).legend, "free, occupied, unknown");

  // The pixels --screenshot writes (its render and renderWithNote, as writeSessionScreenshot does):
  // the colour bar in the bottom-right corner, nothing of it without the legend.
  SessionFiles files;
  files.refresh(s);
  DisplayCloudCache clouds;
  clouds.loadMissing(s, DisplayCloudOptions{}, progress);
  const Scene scene = buildScene(s, clouds, files, SceneOptions{});
  const int w = 640, h = 400;
  auto context = makeOsMesaContext(w, h);
  Renderer renderer;
  renderer.render(scene, defaultCamera(View::Map, scene, w, h), w, h);
  const Legend legend = legendFor(scene, View::Map);
  const auto with = renderWithNote(renderer, w, h, "", &legend);
  const auto without = renderWithNote(renderer, w, h, "", nullptr);
  auto corner = [&](const std::vector<std::uint8_t>& image, auto match) {
    std::size_t n = 0;
    for (int y = h / 2; y < h; ++y)
      for (int x = w / 2; x < w; ++x) {
        const std::size_t i = (static_cast<std::size_t>(y) * w + x) * 4;
        n += match(image[i], image[i + 1], image[i + 2]);
      }
    return n;
  };
  auto pure_blue = [](std::uint8_t r, std::uint8_t g, std::uint8_t b) { return b > 220 && r < 20 && g < 40; };
  EXPECT_GT(corner(with, pure_blue), 20u);
  EXPECT_EQ(corner(without, pure_blue), 0u);
  EXPECT_NE(with, without);
}

TEST(GuiOverlays, AnObstaclePaintedAcrossASavedPlanMarksItStaleWithItsCollisions) {
  const auto dir = plannedSession("overlays_stale_plan");
  PanelDriver d;
  d.open(dir, View::Plan);
  ASSERT_TRUE(d.openSection("plan"));
  d.scrollTo("plan/staleness");
  d.frames(2);
  ASSERT_TRUE(d.app->state().plan_check);
  EXPECT_FALSE(d.app->state().plan_check->stale) << d.app->state().plan_check->summary();
  EXPECT_EQ(d.app->state().plan_check->collisions, 0u) << d.app->state().plan_check->summary();
  auto orange = [](std::uint8_t r, std::uint8_t g, std::uint8_t b) { return r > 200 && g > 110 && g < 170 && b < 100; };
  auto green = [](std::uint8_t r, std::uint8_t g, std::uint8_t b) { return g > 180 && r > 120 && r < 190 && b < 190 && b > 120; };
  EXPECT_EQ(countIn(d.window(), d.box("plan/staleness"), orange), 0u);
  EXPECT_GT(countIn(d.window(), d.box("plan/staleness"), green), 10u);

  // An obstacle stroke across the path (x = 4 m, y 1 to 4 m), then Ctrl+S.
  d.app->state().editor.tool = GridTool::Obstacle;
  d.app->state().editor.brush_radius = 0.2f;
  d.stroke({{4.0, 1.0}, {4.0, 4.0}});
  d.app->state().editor.tool = GridTool::Navigate;
  d.key(GLFW_KEY_S, /*ctrl=*/true);
  EXPECT_FALSE(d.app->hasUnsavedChanges());
  d.scrollTo("plan/staleness");
  d.frames(2);
  ASSERT_TRUE(d.app->state().plan_check);
  const session::PlanStaleness stale = *d.app->state().plan_check;
  EXPECT_TRUE(stale.stale) << stale.summary();
  EXPECT_GE(stale.collisions, 2u) << stale.summary();  // both passes along y = 2 and y = 3 cross it
  EXPECT_GT(countIn(d.window(), d.box("plan/staleness"), orange), 10u);  // the label turned orange
  capture(d, "gui-plan-stale.png");

  // Reopened, the saved plan is still stale, with the same collisions.
  ASSERT_TRUE(d.app->openSession(dir));
  d.openSection("plan");
  d.scrollTo("plan/staleness");
  d.frames(2);
  ASSERT_TRUE(d.app->state().plan_check);
  EXPECT_TRUE(d.app->state().plan_check->stale);
  EXPECT_EQ(d.app->state().plan_check->collisions, stale.collisions);
}

TEST(GuiOverlays, ACorruptSessionFileOffersItsBackupAndWritesNothingUntilSaved) {
  const auto dir = test::freshTempDir("overlays_backup");
  test::makeGuiTestSession(dir, 3, 1, [](session::Session& s) { s.name = "saved twice"; });  // .bak: the first save
  const std::string backup = readText(dir / "session.json.bak");
  { std::ofstream(dir / "session.json", std::ios::trunc) << "{\"format_version\": 1, \"name\": \"torn"; }
  PanelDriver d;
  EXPECT_FALSE(d.app->openSession(dir));
  EXPECT_TRUE(d.app->state().backup_prompt);
  d.frames(2);
  ASSERT_TRUE(d.has("backup/open"));
  EXPECT_NE(d.app->state().backup_text.find("session.json.bak"), std::string::npos) << d.app->state().backup_text;
  // Cancel: nothing opened.
  d.click("backup/cancel");
  EXPECT_FALSE(d.app->hasSession());
  EXPECT_FALSE(d.app->openSession(dir));
  d.frames(2);
  d.click("backup/open");
  ASSERT_TRUE(d.app->hasSession());
  EXPECT_EQ(d.app->session().name, "gui test");  // the first save's content
  EXPECT_TRUE(d.app->hasUnsavedChanges());
  d.app->state().hit_boxes.erase("session/unsaved");
  d.frames(2);
  EXPECT_TRUE(d.has("session/unsaved"));  // the header says "(unsaved changes)"
  EXPECT_EQ(readText(dir / "session.json"), "{\"format_version\": 1, \"name\": \"torn");
  EXPECT_EQ(readText(dir / "session.json.bak"), backup);
  d.key(GLFW_KEY_S, /*ctrl=*/true);
  EXPECT_FALSE(d.app->hasUnsavedChanges());
  EXPECT_EQ(session::loadSession(dir).name, "gui test");
}

// A GUI that accepts the session's first loop and autosaves it, then closes without saving: the
// folder holds an autosave that the next open offers to recover. Returns that loop.
session::LoopId autosaveAnAcceptedLoop(const fs::path& dir) {
  const session::LoopId loop = session::loadSession(dir).loop_closures.front().id;
  PanelDriver d;
  d.open(dir, View::Map);
  d.app->state().autosave_seconds = 0.f;
  EXPECT_TRUE(d.click("loops/row/" + std::to_string(loop)));
  EXPECT_TRUE(d.click("loops/accept"));
  EXPECT_EQ(d.app->session().findLoop(loop)->status, session::LoopStatus::Accepted);
  d.frames(1);
  d.app->autosaver().wait();
  d.frames(1);
  EXPECT_TRUE(fs::exists(dir / session::kAutosaveFileName));
  return loop;
}

// Two prompts at once (found by the soak, seed 2): an autosave's recover prompt still open when
// another open finds session.json unreadable beside its backup. ImGui keeps one popup per level,
// so the two modals used to replace each other every frame and a click landed on either; now the
// backup prompt waits until the recover prompt is answered, and each one's buttons work.
TEST(GuiOverlays, TwoPromptsAtOnceAreShownOneAfterTheOther) {
  const auto dir = plannedSession("overlays_two_prompts");
  autosaveAnAcceptedLoop(dir);
  ASSERT_FALSE(::testing::Test::HasFailure());
  PanelDriver r;
  r.open(dir, View::Map);
  ASSERT_TRUE(r.app->state().recover_prompt);
  // session.json cut short beside a readable backup, and opened again: the recover prompt stays.
  fs::copy_file(dir / "session.json", dir / "session.json.bak", fs::copy_options::overwrite_existing);
  const std::string saved = readText(dir / "session.json");
  { std::ofstream(dir / "session.json", std::ios::trunc) << saved.substr(0, saved.size() / 2); }
  EXPECT_FALSE(r.app->openSession(dir));
  ASSERT_TRUE(r.app->state().backup_prompt);
  ASSERT_TRUE(r.app->state().recover_prompt);
  // Frame after frame, the recover prompt alone, where it was.
  std::array<float, 4> first{};
  for (int i = 0; i < 6; ++i) {
    r.app->state().hit_boxes.clear();
    r.frames(1);
    if (i < 2) continue;  // a modal sizes itself in its first frames
    EXPECT_TRUE(r.has("recover/later")) << "frame " << i;
    EXPECT_FALSE(r.has("backup/open")) << "frame " << i << ": two modal prompts at once";
    if (i == 2) first = r.box("recover/later");
    EXPECT_EQ(r.box("recover/later"), first) << "frame " << i;
  }
  ASSERT_TRUE(r.click("recover/later"));
  EXPECT_FALSE(r.app->state().recover_prompt);
  // Then the backup prompt, and its button opens the backup.
  r.frames(2);
  ASSERT_TRUE(r.has("backup/open"));
  ASSERT_TRUE(r.click("backup/open"));
  r.frames(1);
  EXPECT_FALSE(r.app->state().backup_prompt);
  EXPECT_TRUE(r.app->hasUnsavedChanges()) << "the backup opens as unsaved changes";
}

TEST(GuiOverlays, AfterRecoverTheHeaderSaysUnsavedAndUndoGoesBackToTheSavedSession) {
  const auto dir = plannedSession("overlays_recover");
  const session::LoopId loop = autosaveAnAcceptedLoop(dir);
  ASSERT_FALSE(::testing::Test::HasFailure());
  PanelDriver r;
  r.open(dir, View::Map);
  ASSERT_TRUE(r.app->state().recover_prompt);
  EXPECT_EQ(r.app->session().findLoop(loop)->status, session::LoopStatus::Proposed);
  r.frames(1);
  ASSERT_TRUE(r.click("recover/recover"));
  EXPECT_EQ(r.app->session().findLoop(loop)->status, session::LoopStatus::Accepted);
  EXPECT_TRUE(r.app->hasUnsavedChanges());
  EXPECT_TRUE(r.app->stack().canUndo());
  EXPECT_EQ(r.app->stack().undoLabel(), "recover the autosave");
  r.app->state().hit_boxes.erase("session/unsaved");
  r.frames(2);
  EXPECT_TRUE(r.has("session/unsaved"));
  // Undo (the Session panel's button, enabled): the session as saved, nothing unsaved.
  ASSERT_TRUE(r.click("session/undo"));
  r.frames(1);
  EXPECT_EQ(r.app->session().findLoop(loop)->status, session::LoopStatus::Proposed);
  EXPECT_FALSE(r.app->hasUnsavedChanges());
  r.app->state().hit_boxes.erase("session/unsaved");
  r.frames(2);
  EXPECT_FALSE(r.app->state().hit_boxes.count("session/unsaved"));
  ASSERT_TRUE(r.click("session/redo"));
  EXPECT_EQ(r.app->session().findLoop(loop)->status, session::LoopStatus::Accepted);
  EXPECT_TRUE(r.app->hasUnsavedChanges());
}

}  // namespace
}  // namespace mapstation::gui
