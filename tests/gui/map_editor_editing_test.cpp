// The grid editor, driven headlessly with synthetic ImGui 1.86 input (io.MousePos, io.MouseDown[],
// io.KeysDown[]) over OSMesa frames: the cursor on the grid plane, strokes and their undo, the
// eraser, no-go polygons, saving the map and mask, and what a stroke costs to draw. (Unsaved
// edits, prompts and autosave: map_editor_unsaved_test.cpp.)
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

// Enter and Esc tapped between two frames (never down at frame time) still close and cancel the
// polygon: the editor reads the key events, not only ImGui's key state (#18, quick taps).
TEST(MapEditor, QuickTapsOfEnterAndEscCloseAndCancelThePolygon) {
  const auto dir = makeSessionWithGrid("map_editor_nogo_taps");
  Driver d;
  d.open(dir);
  d.app->state().editor.tool = GridTool::NoGoPolygon;
  d.clickAt(d.pixelOf(5.0, 1.0));
  d.clickAt(d.pixelOf(8.0, 1.0));
  ASSERT_EQ(d.app->mapEditor().polygon().size(), 2u);
  d.tap(GLFW_KEY_ESCAPE);
  EXPECT_TRUE(d.app->mapEditor().polygon().empty());
  EXPECT_EQ(d.app->stack().size(), 0u);
  d.clickAt(d.pixelOf(5.0, 1.0));
  d.clickAt(d.pixelOf(8.0, 1.0));
  d.clickAt(d.pixelOf(8.0, 3.0));
  ASSERT_EQ(d.app->mapEditor().polygon().size(), 3u);
  d.tap(GLFW_KEY_ENTER);
  EXPECT_TRUE(d.app->mapEditor().polygon().empty());
  EXPECT_EQ(d.app->stack().size(), 1u);
  EXPECT_GT(d.layers().nogo.count(), 200u);  // the 3 m^2 triangle, as with a held Enter
}

// The legend is drawn over the map: a click on it adds no polygon vertex (the soak's seed 11 closed a
// pending no-go polygon through it), a click beside it still does.
TEST(MapEditor, AClickOnTheLegendIsNoClickOnTheMap) {
  const auto dir = makeSessionWithGrid("map_editor_legend_click");
  Driver d;
  d.open(dir);
  d.app->state().editor.tool = GridTool::NoGoPolygon;
  d.clickAt(d.pixelOf(5.0, 1.0));
  d.clickAt(d.pixelOf(8.0, 1.0));
  ASSERT_EQ(d.app->mapEditor().polygon().size(), 2u);
  const auto box = d.app->state().hit_boxes["view/legend"];
  ASSERT_GT(box[2], box[0]) << "no legend drawn";
  d.clickAt(ImVec2(0.5f * (box[0] + box[2]), 0.5f * (box[1] + box[3])));
  d.clickAt(ImVec2(0.5f * (box[0] + box[2]), 0.5f * (box[1] + box[3])));
  EXPECT_EQ(d.app->mapEditor().polygon().size(), 2u);
  EXPECT_EQ(d.app->stack().size(), 0u);
  d.clickAt(d.pixelOf(8.0, 3.0));
  EXPECT_EQ(d.app->mapEditor().polygon().size(), 3u);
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
