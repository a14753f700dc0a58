// The grid editor, the "Save changes?" prompt and autosave with recovery, driven headlessly with
// synthetic ImGui 1.86 input (io.MousePos, io.MouseDown[], io.KeysDown[]) over OSMesa frames.
#include <gtest/gtest.h>
#include <imgui.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <sstream>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>  // key numbers (the headless platform maps keys like the GLFW backend)

#include "gui_test_driver.hpp"
#include "gui_test_session.hpp"
#include "mapstation/gui/map_editor.hpp"
#include "mapstation/io/grid_map_io.hpp"
#include "mapstation/session/autosave.hpp"
#include "mapstation/session/session_parts.hpp"
#include "test_data.hpp"

namespace mapstation::gui {
namespace {

using geometry::Occupancy;

std::string readText(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The GUI test session plus a 16 x 12 m grid at 0.1 m: free, a wall along y = -4.
std::filesystem::path makeSessionWithGrid(const std::string& name) {
  const auto dir = test::freshTempDir(name);
  test::makeGuiTestSession(dir, 4, 1, [&dir](session::Session& s) {
    geometry::OccupancyGrid grid(160, 120, 0.1, Occupancy::Free);
    grid.origin_x = -4.0;
    grid.origin_y = -6.0;
    for (int x = 0; x < grid.width; ++x) grid.at(x, 20) = Occupancy::Occupied;
    std::filesystem::create_directories(dir / "map");
    io::writeGridMap(dir / "map" / "grid.yaml", grid);
    s.grid_map = "map/grid.yaml";
  });
  return dir;
}

// The shared driver, opening sessions in the grid view with the grid loaded for editing.
struct Driver : test::GuiTestDriver {
  void open(const std::filesystem::path& dir) {
    ASSERT_TRUE(app->openSession(dir));
    app->state().view = View::Grid;
    app->state().request_frame = true;
    waitForClouds();
    frames(2);
    ASSERT_TRUE(app->mapEditor().grid()) << "the grid was not opened for editing";
  }
  const mapping::GridLayers& layers() { return *app->mapEditor().grid(); }
  Occupancy cellAt(double x, double y) {
    const Eigen::Vector2i c = mapping::cellOf(layers().grid, {x, y});
    return layers().grid.at(c.x(), c.y());
  }
  // One obstacle stroke across free cells (y = 2 m, x = 5 to 7 m); returns the cells with it.
  std::vector<Occupancy> paintAnObstacle() {
    app->state().editor.tool = GridTool::Obstacle;
    stroke({{5.0, 2.0}, {7.0, 2.0}});
    return layers().grid.cells;
  }
  // One stroke of the Free brush over the wall (y = -4 m, x = 5 to 7 m).
  void freeSomeOfTheWall() {
    app->state().editor.tool = GridTool::Free;
    stroke({{5.0, -4.0}, {7.0, -4.0}});
  }
  // The Session panel's Open for `folder`, and two frames for a prompt to show.
  void pressOpen(const std::filesystem::path& folder) {
    app->state().open_path = folder.string();
    frames(1);
    click("session/open");
    frames(2);
  }
  // Presses "<step>/run" and draws two frames; true when the step's job then runs (no question
  // comes first: the steps read the session's grid, unsaved edits included).
  bool pressRun(const std::string& step) {
    scrollTo(step + "/run");
    click(step + "/run");
    frames(2);
    return app->jobs().running() || app->jobs().progress().run > 0;
  }
  // A frame for a due autosave to start, its worker waited for, a frame to take its result.
  void finishAutosave() {
    frames(1);
    app->autosaver().wait();
    frames(1);
  }
};

// The cells of a grid map as they are on disk.
std::vector<Occupancy> cellsOnDisk(const std::filesystem::path& yaml) { return session::readGridFiles(yaml)->grid.cells; }

std::size_t countColor(const std::vector<std::uint8_t>& image, const Rgba& color) {
  std::size_t n = 0;
  for (std::size_t i = 0; i + 3 < image.size(); i += 4) {
    n += image[i] == color[0] && image[i + 1] == color[1] && image[i + 2] == color[2];
  }
  return n;
}

TEST(MapEditor, CursorUnprojectsOntoTheGridPlane) {
  OrbitCamera camera;
  camera.target = Eigen::Vector3f(3, 2, 0);
  camera.distance = 20;
  for (const auto& world : {Eigen::Vector3f(3, 2, -0.5f), Eigen::Vector3f(5.5f, -1.f, -0.5f), Eigen::Vector3f(0, 4, -0.5f)}) {
    const Eigen::Vector2f px = worldToPixels(camera, 1280, 900, world);
    const auto hit = cursorOnPlane(camera, 1280, 900, px.x(), px.y(), -0.5);
    ASSERT_TRUE(hit);
    EXPECT_NEAR(hit->x(), world.x(), 1e-3);
    EXPECT_NEAR(hit->y(), world.y(), 1e-3);
  }
  camera.topView();
  const Eigen::Vector2f px = worldToPixels(camera, 1280, 900, Eigen::Vector3f(1, 1, 0));
  const auto hit = cursorOnPlane(camera, 1280, 900, px.x(), px.y(), 0.0);
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->x(), 1.0, 1e-3);
}

TEST(MapEditor, StrokeIsOneUndoAndTheTextureFollows) {
  const auto dir = makeSessionWithGrid("map_editor_stroke");
  Driver d;
  d.open(dir);
  const auto original = d.layers().grid.cells;
  const auto before_image = d.app->renderer().readColor();
  const std::size_t dark_before = countColor(before_image, palette::kOccupied);

  d.app->state().editor.tool = GridTool::Obstacle;
  d.app->state().editor.brush_radius = 0.3f;
  {
    // While the button is held the stroke is shown live (the texture follows it), but the
    // session's grid changes only when the stroke becomes a command on mouse up.
    ImGuiIO& io = ImGui::GetIO();
    io.MousePos = d.pixelOf(3.0, 4.0);
    d.frames(1);
    io.MouseDown[0] = true;
    d.frames(1);
    io.MousePos = d.pixelOf(4.0, 4.0);
    d.frames(2);
    EXPECT_TRUE(d.app->mapEditor().stroking());
    EXPECT_EQ(d.app->stack().size(), 0u);
    EXPECT_EQ(d.cellAt(3.5, 4.0), Occupancy::Free);
    EXPECT_EQ(d.app->session().revisions.grid, 0u);
    EXPECT_GT(countColor(d.app->renderer().readColor(), palette::kOccupied), dark_before + 100)
        << "the grid texture must update while painting";
    d.key(GLFW_KEY_Z, /*ctrl=*/true);  // undo mid-stroke drops the stroke, never a half-applied diff
    io.MouseDown[0] = false;
    d.frames(1);
    EXPECT_FALSE(d.app->mapEditor().stroking());
    EXPECT_EQ(d.app->stack().size(), 0u);
    EXPECT_EQ(d.layers().grid.cells, original);
  }
  d.stroke({{5.0, 0.0}, {6.0, 0.5}, {7.0, 1.0}, {8.0, 1.5}, {9.0, 2.0}});
  EXPECT_EQ(d.app->stack().size(), 1u) << "a stroke must be one undo entry, not one per frame";
  EXPECT_EQ(d.cellAt(5.0, 0.0), Occupancy::Occupied);
  EXPECT_EQ(d.cellAt(7.0, 1.0), Occupancy::Occupied);
  EXPECT_EQ(d.cellAt(9.0, 2.0), Occupancy::Occupied);
  EXPECT_EQ(d.cellAt(7.0, 3.0), Occupancy::Free);
  const auto painted = d.layers().grid.cells;
  std::size_t changed = 0;
  for (std::size_t i = 0; i < painted.size(); ++i) changed += painted[i] != original[i];
  EXPECT_GT(changed, 100u);
  EXPECT_FALSE(d.app->stack().isClean());
  EXPECT_TRUE(d.app->hasUnsavedChanges());

  // The texture shows the stroke (read back from the renderer).
  d.app->state().editor.tool = GridTool::Navigate;  // no brush ring in the picture
  d.frames(2);
  const std::size_t dark_after = countColor(d.app->renderer().readColor(), palette::kOccupied);
  EXPECT_GT(dark_after, dark_before + 200) << "the grid texture did not update after the stroke";

  d.key(GLFW_KEY_Z, /*ctrl=*/true);
  EXPECT_EQ(d.layers().grid.cells, original) << "undo must restore every cell exactly";
  EXPECT_TRUE(d.app->stack().isClean());
  d.frames(1);
  EXPECT_EQ(countColor(d.app->renderer().readColor(), palette::kOccupied), dark_before);
  d.key(GLFW_KEY_Z, /*ctrl=*/true, /*shift=*/true);
  EXPECT_EQ(d.layers().grid.cells, painted);
}

TEST(MapEditor, EraserRestoresTheOpenedMapAndBrushesShareTheHistoryWithLoops) {
  const auto dir = makeSessionWithGrid("map_editor_eraser");
  Driver d;
  d.open(dir);
  const auto original = d.layers().grid.cells;
  d.app->state().editor.tool = GridTool::Unknown;
  d.app->state().editor.brush_radius = 0.4f;
  d.stroke({{6.0, -2.0}, {8.0, -2.0}});  // across the wall at y = -4? no: free cells only
  d.stroke({{6.0, -4.0}, {8.0, -4.0}});  // over the wall
  EXPECT_EQ(d.cellAt(7.0, -3.95), Occupancy::Unknown);
  d.app->state().editor.tool = GridTool::Restore;
  d.stroke({{5.5, -4.0}, {8.5, -4.0}});
  d.stroke({{5.5, -2.0}, {8.5, -2.0}});
  EXPECT_EQ(d.layers().grid.cells, original) << "the eraser brings back the map as opened";
  EXPECT_EQ(d.app->stack().size(), 4u);
  // A loop edit goes on the same stack; undo walks back through both kinds.
  d.app->state().editor.tool = GridTool::Navigate;
  d.frames(1);
  d.app->state().selected_loop = 1;
  d.key(GLFW_KEY_A);
  EXPECT_EQ(d.app->stack().size(), 5u);
  EXPECT_EQ(d.app->session().findLoop(1)->status, session::LoopStatus::Accepted);
  d.key(GLFW_KEY_Z, true);
  d.key(GLFW_KEY_Z, true);
  EXPECT_EQ(d.app->session().findLoop(1)->status, session::LoopStatus::Proposed);
  EXPECT_NE(d.layers().grid.cells, original);  // the last restore stroke is undone

  // A new session starts its revisions and layer keys at 0 again: the renderer's caches go.
  EXPECT_GT(d.app->renderer().cachedLayers(), 0u);
  d.app->setSession(session::loadSession(dir));
  EXPECT_EQ(d.app->renderer().cachedLayers(), 0u);
  EXPECT_FALSE(d.app->mapEditor().grid());
  d.frames(2);
  ASSERT_TRUE(d.app->mapEditor().grid());
  EXPECT_EQ(d.layers().grid.cells, original);  // re-read from the file: nothing was saved
}

TEST(MapEditor, NoGoPolygonThenSaveWritesTheMapAndMask) {
  const auto dir = makeSessionWithGrid("map_editor_nogo_save");
  const auto yaml = dir / "map" / "grid.yaml";
  const std::string pgm_before = readText(dir / "map" / "grid.pgm");
  Driver d;
  d.open(dir);
  d.app->state().editor.tool = GridTool::NoGoPolygon;
  d.clickAt(d.pixelOf(5.0, 1.0));
  d.clickAt(d.pixelOf(8.0, 1.0));
  d.clickAt(d.pixelOf(8.0, 3.0));
  EXPECT_EQ(d.app->mapEditor().polygon().size(), 3u);
  EXPECT_EQ(d.layers().nogo.count(), 0u);
  d.key(GLFW_KEY_ENTER);
  EXPECT_TRUE(d.app->mapEditor().polygon().empty());
  EXPECT_EQ(d.app->stack().size(), 1u);
  const std::size_t nogo = d.layers().nogo.count();
  EXPECT_GT(nogo, 200u);  // a 3 x 2 m triangle: 3 m^2, 300 cells
  EXPECT_LT(nogo, 400u);
  const Eigen::Vector2i inside = mapping::cellOf(d.layers().grid, {7.5, 1.5});
  EXPECT_TRUE(d.layers().nogo.isNoGo(inside.x(), inside.y()));
  const Eigen::Vector2i outside = mapping::cellOf(d.layers().grid, {5.5, 2.5});
  EXPECT_FALSE(d.layers().nogo.isNoGo(outside.x(), outside.y()));

  // Esc cancels a polygon in progress; a double-click closes one.
  d.clickAt(d.pixelOf(9.0, 1.0));
  d.clickAt(d.pixelOf(10.0, 1.0));
  EXPECT_EQ(d.app->mapEditor().polygon().size(), 2u);
  d.key(GLFW_KEY_ESCAPE);
  EXPECT_TRUE(d.app->mapEditor().polygon().empty());
  EXPECT_EQ(d.app->stack().size(), 1u);
  d.clickAt(d.pixelOf(9.0, 2.0));
  d.clickAt(d.pixelOf(10.0, 2.0));
  ImGuiIO& io = ImGui::GetIO();
  io.MousePos = d.pixelOf(10.0, 3.0);
  d.frames(1);
  for (int k = 0; k < 2; ++k) {
    io.MouseDown[0] = true;
    d.frames(1);
    io.MouseDown[0] = false;
    d.frames(1);
  }
  EXPECT_EQ(d.app->stack().size(), 2u);
  EXPECT_TRUE(d.app->mapEditor().polygon().empty());
  const std::size_t nogo_total = d.layers().nogo.count();
  EXPECT_GT(nogo_total, nogo);

  // A brush stroke too, then Ctrl+S: map and mask on disk, re-opened with the edits.
  d.app->state().editor.tool = GridTool::Obstacle;
  d.stroke({{5.0, 4.0}, {7.0, 4.0}});
  const mapping::GridLayers edited = d.layers();
  d.key(GLFW_KEY_S, /*ctrl=*/true);
  EXPECT_TRUE(d.app->stack().isClean());
  EXPECT_FALSE(d.app->hasUnsavedChanges());
  EXPECT_NE(readText(dir / "map" / "grid.pgm"), pgm_before);
  ASSERT_TRUE(std::filesystem::exists(mapping::noGoMaskPathFor(yaml)));
  const auto back = session::readGridFiles(yaml);
  EXPECT_EQ(back->grid.cells, edited.grid.cells);
  EXPECT_EQ(back->nogo.nogo, edited.nogo.nogo);

  d.app.reset();  // one ImGui context at a time
  Driver again;
  again.open(dir);
  EXPECT_EQ(again.layers().grid.cells, edited.grid.cells);
  EXPECT_EQ(again.layers().nogo.count(), nogo_total);
  EXPECT_FALSE(again.app->state().recover_prompt);
}

TEST(MapEditor, ClosingWithUnsavedEditsAsksSaveDiscardCancel) {
  const auto dir = makeSessionWithGrid("map_editor_close");
  {
    Driver d;
    d.open(dir);
    d.app->requestClose();  // nothing to save: closes at once
    EXPECT_TRUE(d.app->wantsQuit());
  }
  {
    Driver e;
    e.open(dir);
    e.freeSomeOfTheWall();
    ASSERT_TRUE(e.app->hasUnsavedChanges());
    e.app->requestClose();  // the window's close button
    e.frames(3);
    EXPECT_TRUE(e.app->state().close_prompt);
    EXPECT_FALSE(e.app->wantsQuit());
    e.click("close/cancel");
    EXPECT_FALSE(e.app->wantsQuit());
    EXPECT_FALSE(e.app->state().close_prompt);
    EXPECT_TRUE(e.app->hasUnsavedChanges());

    e.key(GLFW_KEY_Q, /*ctrl=*/true);  // the quit shortcut asks too
    e.frames(2);
    EXPECT_TRUE(e.app->state().close_prompt);
    EXPECT_FALSE(e.app->wantsQuit());
    e.click("close/discard");
    EXPECT_TRUE(e.app->wantsQuit());
    EXPECT_NE(cellsOnDisk(dir / "map" / "grid.yaml"), e.layers().grid.cells) << "Discard must not write the map";
  }
  Driver f;
  f.open(dir);
  f.freeSomeOfTheWall();
  f.app->requestClose();
  f.frames(3);
  f.click("close/save");
  EXPECT_TRUE(f.app->wantsQuit());
  EXPECT_EQ(cellsOnDisk(dir / "map" / "grid.yaml"), f.layers().grid.cells);
}

TEST(MapEditor, AutosaveAfterTheIntervalThenRecoverOnReopen) {
  const auto dir = makeSessionWithGrid("map_editor_autosave");
  const std::string session_json = readText(dir / "session.json");
  const auto autosave_file = dir / session::kAutosaveFileName;
  const auto grid_autosave = dir / session::kGridAutosaveFileName;
  auto now = std::chrono::steady_clock::now();
  mapping::GridLayers edited;
  {
    Driver d;
    d.app->setClock([&now] { return now; });
    d.open(dir);
    EXPECT_FLOAT_EQ(d.app->state().autosave_seconds, 60.f);
    d.app->state().editor.tool = GridTool::Obstacle;
    d.stroke({{5.0, 2.0}, {7.0, 3.0}});
    d.app->state().editor.tool = GridTool::NoGoBrush;
    d.stroke({{8.0, -2.0}, {9.0, -2.0}});
    edited = d.layers();
    d.app->state().selected_loop = 1;
    d.app->state().editor.tool = GridTool::Navigate;
    d.frames(1);
    d.key(GLFW_KEY_R);  // reject the loop: a session edit besides the grid
    ASSERT_EQ(d.app->stack().size(), 3u);
    now += std::chrono::seconds(30);
    d.frames(3);
    EXPECT_FALSE(std::filesystem::exists(autosave_file)) << "autosaved before the interval";
    now += std::chrono::seconds(31);
    d.finishAutosave();
    EXPECT_TRUE(std::filesystem::exists(autosave_file));
    EXPECT_TRUE(std::filesystem::exists(grid_autosave));
    EXPECT_EQ(readText(dir / "session.json"), session_json) << "autosave must never touch session.json";
    bool logged = false;
    for (const auto& line : d.app->state().log) logged |= line.text.find("autosaved") != std::string::npos;
    EXPECT_TRUE(logged);
    // The app goes away without saving (a crash, as far as the files know).
  }
  EXPECT_EQ(session::inspectAutosave(dir).state, session::AutosaveState::Recoverable);

  Driver r;
  r.open(dir);
  EXPECT_TRUE(r.app->state().recover_prompt) << r.app->state().log.back().text;
  EXPECT_EQ(r.layers().grid.cells.size(), edited.grid.cells.size());
  EXPECT_NE(r.layers().grid.cells, edited.grid.cells);  // on disk: not yet recovered
  r.frames(2);
  r.click("recover/recover");
  EXPECT_FALSE(r.app->state().recover_prompt);
  EXPECT_EQ(r.app->session().findLoop(1)->status, session::LoopStatus::Rejected);
  ASSERT_TRUE(r.app->mapEditor().grid());
  EXPECT_EQ(r.layers().grid.cells, edited.grid.cells);
  EXPECT_EQ(r.layers().nogo.count(), edited.nogo.count());
  EXPECT_TRUE(r.app->hasUnsavedChanges());
  // Saving makes it the session and removes the autosave.
  r.key(GLFW_KEY_S, /*ctrl=*/true);
  EXPECT_FALSE(r.app->hasUnsavedChanges());
  EXPECT_FALSE(std::filesystem::exists(autosave_file));
  EXPECT_FALSE(std::filesystem::exists(grid_autosave));
  EXPECT_EQ(session::loadSession(dir).findLoop(1)->status, session::LoopStatus::Rejected);
}

TEST(MapEditor, DiscardingTheRecoveryRemovesTheAutosave) {
  const auto dir = makeSessionWithGrid("map_editor_discard_autosave");
  {
    Driver d;
    d.open(dir);
    d.app->state().autosave_seconds = 0.f;  // at once
    d.app->state().editor.tool = GridTool::Obstacle;
    d.stroke({{5.0, 2.0}, {7.0, 3.0}});
    d.finishAutosave();
    ASSERT_TRUE(std::filesystem::exists(dir / session::kGridAutosaveFileName));
  }
  Driver r;
  r.open(dir);
  ASSERT_TRUE(r.app->state().recover_prompt);
  r.frames(2);
  r.click("recover/discard");
  EXPECT_FALSE(std::filesystem::exists(dir / session::kGridAutosaveFileName));
  EXPECT_FALSE(r.app->hasUnsavedChanges());
  r.app.reset();
  Driver again;
  again.open(dir);
  EXPECT_FALSE(again.app->state().recover_prompt);
}

TEST(MapEditor, OpeningAnotherSessionWithUnsavedEditsAsksSaveDiscardCancel) {
  const auto a = makeSessionWithGrid("map_editor_open_a");
  const auto b = makeSessionWithGrid("map_editor_open_b");
  const auto a_map = a / "map" / "grid.yaml";
  const auto on_disk = cellsOnDisk(a_map);
  Driver d;
  d.open(a);
  const auto painted = d.paintAnObstacle();
  ASSERT_NE(painted, on_disk);
  d.app->state().editor.tool = GridTool::Navigate;
  d.frames(1);

  // Open (the Session panel's button) with unsaved edits: the prompt, nothing opened yet.
  d.pressOpen(b);
  EXPECT_TRUE(d.app->state().close_prompt);
  EXPECT_EQ(d.app->state().open_after_prompt, b.string());
  EXPECT_EQ(d.app->session().folder, a);
  EXPECT_FALSE(d.app->wantsQuit());

  // Cancel: the session stays, edits and all.
  d.click("close/cancel");
  EXPECT_FALSE(d.app->state().close_prompt);
  EXPECT_TRUE(d.app->state().open_after_prompt.empty());
  EXPECT_EQ(d.app->session().folder, a);
  EXPECT_EQ(d.layers().grid.cells, painted);
  EXPECT_TRUE(d.app->hasUnsavedChanges());

  // Save: the map is written, then the other session opens.
  d.pressOpen(b);
  ASSERT_TRUE(d.app->state().close_prompt);
  d.click("close/save");
  EXPECT_EQ(d.app->session().folder, b);
  EXPECT_FALSE(d.app->wantsQuit()) << "the prompt before opening must not quit";
  EXPECT_FALSE(d.app->hasUnsavedChanges());
  EXPECT_EQ(cellsOnDisk(a_map), painted);
  ASSERT_FALSE(d.app->state().recent.empty());
  EXPECT_EQ(d.app->state().recent.front(), b.string());

  // Nothing unsaved in b: opening a again does not ask.
  d.app->requestOpen(a);
  EXPECT_FALSE(d.app->state().close_prompt);
  EXPECT_EQ(d.app->session().folder, a);

  // Discard: the other session opens and the edits are gone, from memory and from the autosave.
  d.frames(2);
  d.app->state().autosave_seconds = 0.f;
  d.freeSomeOfTheWall();
  d.finishAutosave();
  ASSERT_TRUE(std::filesystem::exists(a / session::kGridAutosaveFileName));
  d.app->state().editor.tool = GridTool::Navigate;
  d.pressOpen(b);
  ASSERT_TRUE(d.app->state().close_prompt);
  d.click("close/discard");
  EXPECT_EQ(d.app->session().folder, b);
  EXPECT_FALSE(d.app->wantsQuit());
  EXPECT_FALSE(d.app->hasUnsavedChanges());
  EXPECT_EQ(cellsOnDisk(a_map), painted) << "Discard must not write the map";
  EXPECT_FALSE(std::filesystem::exists(a / session::kGridAutosaveFileName));
  EXPECT_FALSE(std::filesystem::exists(a / session::kAutosaveFileName));

  // A folder that cannot be opened after Discard: the current session stays, unsaved edits too.
  d.frames(2);
  d.paintAnObstacle();
  d.app->requestOpen(b / "no-such-session");
  d.frames(2);
  d.click("close/discard");
  EXPECT_EQ(d.app->session().folder, b);
  EXPECT_TRUE(d.app->hasUnsavedChanges());
}

// The steps read the session's grid, which holds the unsaved edits: nothing asks before a run.
// Flatten's result replaces the edited grid as one undoable command, and undo brings the edits
// back; nothing is written until the operator saves.
TEST(MapEditor, FlatteningAfterPaintingRunsAtOnceAndUndoBringsTheEditsBack) {
  const auto dir = makeSessionWithGrid("map_editor_flatten");
  const auto old_map = dir / "map" / "grid.yaml";
  const auto on_disk = cellsOnDisk(old_map);
  Driver d;
  d.open(dir);
  const auto painted = d.paintAnObstacle();
  ASSERT_TRUE(d.app->gridHasUnsavedEdits());
  d.app->state().editor.tool = GridTool::Navigate;
  d.app->state().editor.open_map_panel = true;  // the Map (flatten) section with its Run button
  d.frames(3);

  EXPECT_TRUE(d.pressRun("flatten")) << "no question before the run";
  d.waitForJob();
  const std::string first = d.app->session().grid_map;
  EXPECT_NE(first, "map/grid.yaml") << "the flatten result did not arrive";
  ASSERT_TRUE(d.app->mapEditor().grid());
  EXPECT_NE(d.layers().grid.cells, painted);
  EXPECT_EQ(cellsOnDisk(old_map), on_disk) << "nothing is written before a save";
  EXPECT_FALSE(std::filesystem::exists(dir / first)) << "the flatten result is written by the save";
  d.frames(2);
  d.key(GLFW_KEY_Z, /*ctrl=*/true);
  d.frames(2);
  EXPECT_EQ(d.app->session().grid_map, "map/grid.yaml");
  EXPECT_EQ(d.layers().grid.cells, painted) << "undo of flatten brings the painted grid back";
  d.key(GLFW_KEY_Y, /*ctrl=*/true);
  d.frames(2);
  EXPECT_EQ(d.app->session().grid_map, first);
  d.key(GLFW_KEY_S, /*ctrl=*/true);
  EXPECT_EQ(d.layers().grid.cells, cellsOnDisk(dir / first));
  EXPECT_EQ(cellsOnDisk(old_map), on_disk) << "the painted grid was undone away before the save";
}

// The plan step plans on the session's grid: run after painting, it sees the unsaved strokes (the
// BALM workflow test once found the plan driving through a freshly painted obstacle).
TEST(MapEditor, PlanningAfterPaintingSeesTheUnsavedEdits) {
  const auto dir = makeSessionWithGrid("map_editor_plan");
  {
    session::Session s = session::loadSession(dir);
    s.settings["plan"] = {{"time_limit", 0.5}, {"radius", 0.3}};
    session::saveSession(s);
  }
  const auto map = dir / "map" / "grid.yaml";
  const auto on_disk = cellsOnDisk(map);
  Driver d;
  d.open(dir);
  d.paintAnObstacle();
  ASSERT_TRUE(d.app->gridHasUnsavedEdits());
  d.app->state().editor.tool = GridTool::Navigate;
  d.frames(3);
  d.scrollTo("header/plan");
  d.click("header/plan");
  d.frames(3);

  EXPECT_TRUE(d.pressRun("plan"));
  d.waitForJob();
  EXPECT_FALSE(d.app->session().plan.empty()) << d.app->state().last_summary["plan"];
  EXPECT_TRUE(d.app->gridHasUnsavedEdits()) << "the edits stay unsaved";
  EXPECT_EQ(cellsOnDisk(map), on_disk);
  EXPECT_FALSE(std::filesystem::exists(dir / d.app->session().plan)) << "the plan is written by the save";
  d.key(GLFW_KEY_S, /*ctrl=*/true);
  EXPECT_TRUE(std::filesystem::exists(dir / d.app->session().plan));
  EXPECT_NE(cellsOnDisk(map), on_disk);
}

TEST(MapEditor, PaintingRecoloursTheStrokeOnlyAndIdleFramesCostNothing) {
  const auto dir = makeSessionWithGrid("map_editor_incremental");
  Driver d;
  d.open(dir);
  // The editor's layer is coloured as the session scene colours the grid (both views).
  for (const View view : {View::Grid, View::Map}) {
    d.app->state().view = view;
    d.frames(2);
    SessionFiles files;
    files.refresh(d.app->session());
    SceneOptions options;
    options.view = view;
    const Scene reference = buildScene(d.app->session(), d.app->clouds(), files, options);
    ASSERT_TRUE(reference.grid);
    GridLayer layer;
    ASSERT_TRUE(d.app->mapEditor().updateViewLayer(layer, *reference.grid, view == View::Map));
    EXPECT_EQ(layer.cells, reference.grid->cells) << viewName(view);
    EXPECT_EQ(layer.z, reference.grid->z);
  }
  d.app->state().view = View::Grid;
  d.app->state().editor.tool = GridTool::Obstacle;
  ImGuiIO& io = ImGui::GetIO();
  io.MousePos = d.pixelOf(3.0, 4.0);
  d.frames(3);
  // Idle (the brush hovering): no scene rebuild, no recolour, no grid upload.
  const auto builds = d.app->sceneCache().builds();
  const auto recolours = d.app->mapEditor().viewLayerRecolours();
  const auto version = d.app->mapEditor().displayRevision();
  for (int i = 0; i < 3; ++i) {
    d.frames(1);
    EXPECT_FALSE(d.app->lastFrame().grid_uploaded);
  }
  EXPECT_EQ(d.app->sceneCache().builds(), builds);
  EXPECT_EQ(d.app->mapEditor().viewLayerRecolours(), recolours);
  EXPECT_EQ(d.app->mapEditor().displayRevision(), version);

  // Painting: every frame that paints bumps the version and uploads the texture, with only the
  // stroke's cells recoloured and the scene left alone.
  io.MouseDown[0] = true;
  d.frames(1);
  for (int k = 1; k <= 4; ++k) {
    const auto before = d.app->mapEditor().displayRevision();
    io.MousePos = d.pixelOf(3.0 + 0.5 * k, 4.0);
    d.frames(1);
    EXPECT_GT(d.app->mapEditor().displayRevision(), before);
    EXPECT_TRUE(d.app->lastFrame().grid_uploaded) << "step " << k;
  }
  EXPECT_EQ(d.app->sceneCache().builds(), builds) << "a painting frame must not rebuild the scene";
  EXPECT_EQ(d.app->mapEditor().viewLayerRecolours(), recolours) << "a painting frame must recolour the stroke only";
  EXPECT_GT(countColor(d.app->renderer().readColor(), palette::kOccupied), 0u);
  io.MouseDown[0] = false;
  d.frames(2);
  EXPECT_EQ(d.app->stack().size(), 1u);
  // The committed stroke (a command) is coloured whole once, then idle again.
  const auto after_commit = d.app->mapEditor().viewLayerRecolours();
  EXPECT_GT(after_commit, recolours);
  d.frames(3);
  EXPECT_EQ(d.app->mapEditor().viewLayerRecolours(), after_commit);
  EXPECT_FALSE(d.app->lastFrame().grid_uploaded);

  // The no-go tint is in the layer too: shown while the no-go brush paints, gone on undo.
  Rgba tinted = palette::kFree;
  for (int k = 0; k < 3; ++k) tinted[k] = static_cast<std::uint8_t>((2 * kNoGoColor[k] + palette::kFree[k]) / 3);
  EXPECT_EQ(countColor(d.app->renderer().readColor(), tinted), 0u);
  d.app->state().editor.tool = GridTool::NoGoBrush;
  io.MousePos = d.pixelOf(8.0, -1.0);
  d.frames(1);
  io.MouseDown[0] = true;
  d.frames(1);
  io.MousePos = d.pixelOf(9.0, -1.0);
  d.frames(1);
  EXPECT_GT(countColor(d.app->renderer().readColor(), tinted), 50u) << "the tint must show while painting";
  io.MouseDown[0] = false;
  d.frames(1);
  EXPECT_GT(d.app->mapEditor().nogoCells(), 0u);
  EXPECT_EQ(d.app->mapEditor().nogoCells(), d.layers().nogo.count());
  d.key(GLFW_KEY_Z, /*ctrl=*/true);
  d.frames(1);
  EXPECT_EQ(countColor(d.app->renderer().readColor(), tinted), 0u);
  EXPECT_EQ(d.app->mapEditor().nogoCells(), 0u);
}

// Not a check: the picture of the editor in use for the README ($MAPSTATION_EDITOR_SCREENSHOT).
TEST(MapEditor, Screenshot) {
  const char* out = std::getenv("MAPSTATION_EDITOR_SCREENSHOT");
  if (!out || !*out) GTEST_SKIP() << "set MAPSTATION_EDITOR_SCREENSHOT=out.png to render it";
  const auto dir = makeSessionWithGrid("map_editor_screenshot");
  Driver d;
  d.open(dir);
  auto& ui = d.app->state().editor;
  ui.brush_radius = 0.35f;
  ui.tool = GridTool::Obstacle;
  d.stroke({{4.5, -1.0}, {5.5, 0.0}, {7.0, 0.5}, {8.5, 0.2}});
  ui.tool = GridTool::Unknown;
  d.stroke({{9.0, 3.0}, {10.5, 3.5}});
  ui.tool = GridTool::NoGoPolygon;
  for (const auto& p : {Eigen::Vector2d(6.0, 2.0), Eigen::Vector2d(8.5, 2.0), Eigen::Vector2d(8.5, 4.0), Eigen::Vector2d(6.0, 4.5)}) {
    d.clickAt(d.pixelOf(p.x(), p.y()));
  }
  d.key(GLFW_KEY_ENTER);
  d.clickAt(d.pixelOf(1.0, 3.0));
  d.clickAt(d.pixelOf(3.0, 3.5));
  ImGui::GetIO().MousePos = d.pixelOf(2.5, 5.0);
  ui.open_map_panel = true;
  d.frames(3);
  d.captureWindow(out);
  EXPECT_TRUE(std::filesystem::exists(out));
}

}  // namespace
}  // namespace mapstation::gui
