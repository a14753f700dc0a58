// Unsaved grid edits, driven headlessly with synthetic ImGui 1.86 input over OSMesa frames: the
// "Save changes?" prompt on closing or opening another session, autosave with recovery, and the
// flatten and plan steps run on the edited grid. (Painting and saving: map_editor_editing_test.cpp.)
#include <gtest/gtest.h>
#include <imgui.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <sstream>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>  // key numbers (the headless platform maps keys like the GLFW backend)

#include "map_editor_test_driver.hpp"
#include "mapstation/gui/map_editor.hpp"
#include "mapstation/io/grid_map_io.hpp"
#include "mapstation/session/autosave.hpp"
#include "mapstation/session/session_parts.hpp"
#include "test_data.hpp"

namespace mapstation::gui {
namespace {

using namespace map_editor_test;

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

}  // namespace
}  // namespace mapstation::gui
