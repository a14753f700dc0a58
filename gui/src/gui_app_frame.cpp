// The steps of GuiApp::frame(): ImGui's frame and the panels (with the input they take), the
// scene of this frame (the session's, decorated by the grid editor), the camera requests (top
// view, frame all), the 3D render on demand with its adaptive budget, and the window's picture.
// Also the key queue and the idle test the window loop waits on.
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>

#include "gl_functions.hpp"
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <utility>

#include "mapstation/gui/crop_tool.hpp"
#include "mapstation/gui/gui_app.hpp"
#include "mapstation/gui/map_editor.hpp"
#include "mapstation/gui/map_view.hpp"
#include "mapstation/gui/measure_tool_ui.hpp"
#include "mapstation/gui/panels.hpp"
#include "mapstation/gui/png_image.hpp"
#include "mapstation/gui/screenshot.hpp"
#include "mapstation/gui/step_panels.hpp"
#include "mapstation/gui/step_inputs.hpp"  // grid lock (#18)
#include "legend.hpp"
#include "window_pixels.hpp"

namespace mapstation::gui {
namespace {

// The window rectangle the panels left to the 3D view (the whole window before they said).
Viewport viewportOf(const std::array<float, 4>& r, int w, int h) {
  if (r[2] <= r[0] || r[3] <= r[1]) return {0.f, 0.f, static_cast<float>(w), static_cast<float>(h)};
  return {r[0], r[1], r[2], r[3]};
}

// Where a scan's display points lie in the world (a sample of them), else 10 m about its pose;
// empty without a pose.
Eigen::AlignedBox3f scanBounds(const session::Session& session, const DisplayCloudCache& clouds, session::ScanId id) {
  Eigen::AlignedBox3f box;
  const session::Scan* scan = session.findScan(id);
  const auto pose = scan ? scan->bestPose() : std::nullopt;
  if (!pose) return box;
  const Eigen::Isometry3f T = pose->cast<float>();
  if (const auto points = clouds.get(id); points && !points->empty()) {
    const std::size_t step = std::max<std::size_t>(1, points->size() / 4000);  // shuffled: any stride samples
    for (std::size_t i = 0; i < points->size(); i += step) box.extend(T * (*points)[i].head<3>());
  }
  if (box.isEmpty()) {
    const Eigen::Vector3f p = T.translation();
    box.extend(p - Eigen::Vector3f::Constant(5.f));
    box.extend(p + Eigen::Vector3f::Constant(5.f));
  }
  return box;
}

}  // namespace

void GuiApp::onKey(int key, int action, int mods) {
  if (action == GLFW_PRESS) key_presses_.push_back({key, mods});
  quiet_frames_ = 0;
}

void GuiApp::beginImGuiFrame(int w, int h) {
  ImGuiIO& io = ImGui::GetIO();
  if (platform_ == GuiPlatform::Headless) {
    io.DisplaySize = ImVec2(static_cast<float>(w), static_cast<float>(h));
    io.DeltaTime = 1.0f / 30.0f;
  }
  ImGui_ImplOpenGL3_NewFrame();
  if (platform_ == GuiPlatform::Glfw) ImGui_ImplGlfw_NewFrame();
  ImGui::NewFrame();
  if (has_session_) editor_->sync(session_, state_);
  editor_->report(state_.editor);
  // Grid lock (#18): no grid edit while a job that reads or replaces the grid runs.
  state_.editor.locked = gridLockReason(jobs_->progress());
}

UiCommands GuiApp::drawPanelsAndTakeInput(int w, int h) {
  const ImGuiIO& io = ImGui::GetIO();
  UiCommands commands;
  static const session::Session kNoSession;
  const session::Session& s = has_session_ ? session_ : kNoSession;
  PanelContext ctx{s, has_session_, stack_, jobs_->pipeline().registry()};
  ctx.job = jobs_->progress();
  ctx.loading = loader_.progress();
  ctx.exporting = exporter_.progress();  // Export panel
  ctx.clouds_loaded = clouds_.size();
  ctx.gl_description = gl_description_;
  ctx.frame_ms = frame_ms_;
  ctx.points_drawn = stats_.points_drawn;
  ctx.points_total = stats_.points_total;
  ctx.can_align = jobs_->pipeline().registry().isImplemented("align");
  ctx.files = has_session_ ? &files_ : nullptr;
  ctx.keys = std::exchange(key_presses_, {});
  state_.keys_this_frame = ctx.keys;  // Enter / Esc for the grid editor, crop tool and prompts
  ctx.unsaved = hasUnsavedChanges();  // the header's "(unsaved changes)" (#18)
  handleShortcuts(ctx, state_, commands);
  drawMainPanel(ctx, state_, commands);
  if (has_session_) drawEmptyViewNote(emptyViewReason(session_, files_, state_.view), state_.map_viewport);
  // The colour legend of the scene last drawn (#18).
  if (has_session_) state_.hit_boxes["view/legend"] = drawLegend(legendFor(scene_cache_.last(), state_.view), state_.map_viewport);
  // The legend lies over the 3D view: a press on it is no press on the map, and neither is what
  // follows until the release (as ImGui keeps the mouse for its own windows). A drag begun on the
  // map still ends there when released over the legend.
  const auto& legend = state_.hit_boxes["view/legend"];
  const bool over_legend = legend[2] > legend[0] && io.MousePos.x >= legend[0] && io.MousePos.x <= legend[2] &&
                           io.MousePos.y >= legend[1] && io.MousePos.y <= legend[3];
  bool pressed = false, down = false, released = false;
  for (int b = 0; b < 3; ++b) pressed |= ImGui::IsMouseClicked(b), down |= ImGui::IsMouseDown(b), released |= ImGui::IsMouseReleased(b);
  if (pressed) press_on_legend_ = over_legend;
  const bool mouse_captured = io.WantCaptureMouse || press_on_legend_ || (over_legend && !down && !released);
  // With a grid tool the left button edits the grid (MapEditor); otherwise it orbits and picks.
  const bool editing = has_session_ && editor_->grid() && state_.editor.tool != GridTool::Navigate &&
                       state_.editor.locked.empty();  // grid lock (#18): the mouse navigates
  if (has_session_) editor_->handleInput(session_, stack_, camera_, w, h, state_, mouse_captured, io.WantCaptureKeyboard);
  // Select and crop: with the Crop tool on the left button draws a box (a drag started in the view).
  const bool cropping = has_session_ && !editing && state_.crop.active;
  if (cropping && (!mouse_captured || crop_->dragging())) crop_->handleInput(camera_, w, h, state_);
  if (has_session_) crop_->takeRequests(jobs_->running(), state_, commands);
  // Loop workbench (#18): Ctrl+drag nudges its source scan instead of moving the camera.
  const bool nudging = has_session_ && !editing && !cropping && !mouse_captured && handleLoopWorkbenchDrag(session_, state_, camera_, h);
  if (has_session_ && !editing && !cropping && !nudging && !mouse_captured) handleMapViewInput(session_, *renderer_, camera_, state_, commands);
  // Measure (#18): in measure mode a click picks a drawn map point; its window and labels (not while cropping).
  if (has_session_) drawMeasureTool(session_, state_, camera_, w, h, !editing && !cropping && !mouse_captured);
  if (!down) press_on_legend_ = false;  // after the release frame, which stays off the map too
  ImGui::Render();
  return commands;
}

const Scene& GuiApp::sceneForFrame() {
  static const Scene kNoScene;
  const Scene* scene = &kNoScene;
  // Loop workbench (#18): while a loop is open in it, its two scans alone replace the map.
  if (has_session_) {
    if (const Scene* workbench = workbench_view_.update(session_, clouds_, state_, camera_)) return *workbench;
  }
  if (has_session_) {
    // The grid shown is the session's (edits not saved yet included). The scene cache gets it once
    // per grid (layout, bounds, height); the cells drawn are the editor's view layer, updated in
    // place, so a frame that changes nothing copies nothing and a painting frame recolours only
    // the stroke's cells.
    const bool doc = editor_->grid() != nullptr;
    files_.refresh(session_);
    SceneOptions options;
    options.view = state_.view;
    options.coloring = state_.coloring;
    options.selected_loop = state_.selected_loop;
    options.selected_scan = state_.selected_scan;
    options.marked_scans = state_.add_loop_picks;
    options.point_budget = static_cast<std::size_t>(std::max(0, state_.point_budget));
    options.point_size = state_.point_size;
    options.clip_above_track = state_.clip_above_track;
    options.overlays = state_.overlays;  // #18
    applyStepViewOptions(state_, options);  // ghost trajectory, correction reference, robot
    options.hidden_scans = state_.scan_visibility.hidden;  // per-scan show / hide (#18)
    scene = &scene_cache_.update(session_, clouds_, files_, options);  // rebuilt only when something moved
    editor_->observe(*scene);
    if (doc && (scene->grid || editor_->decorates(state_))) {
      // The cached scene with the editor's grid layer and overlays (polygon, brush ring). The
      // points are copied when the cache rebuilt them; the lines (animation, overlays) every frame.
      if (decorated_points_ != scene_cache_.builds()) decorated_.points = scene->points;
      decorated_points_ = scene_cache_.builds();
      decorated_.lines = scene->lines;
      if (scene->grid) {
        if (!decorated_.grid) decorated_.grid.emplace();
        if (!editor_->updateViewLayer(*decorated_.grid, *scene->grid, state_.view == View::Map)) decorated_.grid = scene->grid;
      } else {
        decorated_.grid.reset();
      }
      decorated_.coloring = scene->coloring;
      decorated_.height_range = scene->height_range;
      decorated_.intensity_range = scene->intensity_range;
      decorated_.value_range = scene->value_range;
      decorated_.background = scene->background;
      decorated_.clip_above = scene->clip_above;
      decorated_.point_budget = scene->point_budget;
      editor_->decorate(decorated_, state_);
      scene = &decorated_;
    }
    scene = &crop_->decorate(session_, *scene, camera_, context_.width(), context_.height(), state_);  // select and crop
    scene = &withMeasureOverlay(*scene, state_.measure);  // Measure (#18): markers and line
  }
  return *scene;
}

void GuiApp::applyCameraRequests(const Scene& scene, int w, int h) {
  const Viewport viewport = viewportOf(state_.map_viewport, w, h);
  if (state_.request_top_view) {
    // Straight down, framed on the scene: the framing keeps the top view (it used to reset the
    // camera to the view's default, which in the map view is not from the top).
    camera_.topView();
    if (!scene.bounds().isEmpty()) frameCamera(camera_, scene, w, h, viewport);
    state_.request_top_view = false;
  }
  if (state_.request_frame && !scene.bounds().isEmpty()) {
    camera_ = defaultCamera(state_.view, scene, w, h, viewport);
    state_.request_frame = false;
  }
  if (const auto id = std::exchange(state_.request_frame_scan, std::nullopt); id && has_session_) {
    frameCamera(camera_, scanBounds(session_, clouds_, *id), w, h, viewport);
  }
}

void GuiApp::renderMapView(const Scene& scene_ref, int w, int h) {
  const Scene* scene = &scene_ref;
  // The 3D view on demand: kept when nothing that changes its picture moved (the renderer
  // compares a signature of the scene, camera, size and budget). While the camera moves the
  // budget adapts to keep the render under state_.move_target_ms; the first frame at rest has
  // no cap: it adds the points the moving frames left out (progressively, see refine_step).
  const Eigen::Matrix4f vp = camera_.viewProjection(std::max(1, w), std::max(1, h));
  std::array<float, 16> view;
  std::copy_n(vp.data(), 16, view.begin());
  const bool moving = last_view_ && *last_view_ != view;
  last_view_ = view;
  if (!state_.adaptive_budget) moving_budget_.reset();
  RenderOptions render_options;
  render_options.reuse_unchanged = state_.render_on_demand;
  if (moving && state_.adaptive_budget) render_options.max_points = moving_budget_.cap();
  // At rest after a capped move, the rest of the budget is added over the next frames, a moving
  // frame's worth at a time (each such frame draws only the added points).
  if (!moving && state_.adaptive_budget && state_.render_on_demand) render_options.refine_step = moving_budget_.cap();
  const auto render_start = std::chrono::steady_clock::now();
  stats_ = renderer_->render(*scene, camera_, w, h, render_options);
  if (moving && state_.adaptive_budget && !stats_.reused && stats_.layers_uploaded == 0 && stats_.points_drawn > 0) {
    glFinish();  // the render's real cost (llvmpipe rasterises on its threads until here)
    render_ms_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - render_start).count();
    const std::size_t full = scene->point_budget > 0 ? std::min(scene->point_budget, stats_.points_total) : stats_.points_total;
    moving_budget_.update(stats_.points_drawn, render_ms_, std::max(5.0, static_cast<double>(state_.move_target_ms)), full);
  }
  state_.moving_budget = moving_budget_.cap();
  noteDrawnForMeasure(state_.measure, *scene, camera_, w, h, stats_.budget);  // Measure (#18) picks in this frame
}

void GuiApp::present(int w, int h) {
  renderer_->blitToDefaultFramebuffer(w, h);
  glViewport(0, 0, w, h);
  ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
}

void GuiApp::noteIdle(const UiCommands& commands) {
  const ImGuiIO& io = ImGui::GetIO();
  bool mouse_down = false;
  for (bool down : io.MouseDown) mouse_down |= down;
  const bool busy = jobs_->running() || loader_.running() || autosaver_.running() || exporter_.running() || state_.plan_playing ||
                    !commands.empty() || mouse_down || io.MouseDelta.x != 0.f || io.MouseDelta.y != 0.f ||
                    io.MouseWheel != 0.f || !stats_.reused || editor_->stroking() || state_.request_frame ||
                    state_.request_top_view;
  quiet_frames_ = busy ? 0 : quiet_frames_ + 1;
}

// A few quiet frames first: ImGui settles hover and focus over the frames after the last input.
bool GuiApp::wantsToWait() const { return quiet_frames_ >= 3 && key_presses_.empty(); }

void GuiApp::captureWindow(int w, int h) {
  const char* env = std::getenv("MAPSTATION_CAPTURE");
  const std::filesystem::path file = env && *env ? env : "mapstation-window.png";
  const std::vector<std::uint8_t> image = readWindowPixels(w, h, platform_ == GuiPlatform::Glfw);
  try {
    writePng(file, w, h, image);
    state_.addLog(LogLevel::Info, "window saved as " + file.string());
  } catch (const std::exception& e) {
    state_.addLog(LogLevel::Error, e.what());
  }
}

}  // namespace mapstation::gui
