#include "mapstation/gui/gui_app.hpp"

#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>

#include "gl_functions.hpp"
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <iostream>
#include <stdexcept>
#include <utility>

#include "mapstation/gui/map_editor.hpp"
#include "mapstation/gui/map_view.hpp"
#include "mapstation/gui/panels.hpp"
#include "mapstation/gui/png_image.hpp"
#include "mapstation/gui/step_panels.hpp"
#include "mapstation/io/point_cloud_io.hpp"
#include "mapstation/registration/register_clouds.hpp"
#include "mapstation/gui/screenshot.hpp"

namespace mapstation::gui {
namespace {

// The headless platform maps ImGui's named keys onto GLFW's numbers, as the GLFW backend does,
// so shortcuts read the same io.KeysDown[] indices in both.
void mapKeysLikeGlfw(ImGuiIO& io) {
  io.KeyMap[ImGuiKey_Tab] = GLFW_KEY_TAB;
  io.KeyMap[ImGuiKey_LeftArrow] = GLFW_KEY_LEFT;
  io.KeyMap[ImGuiKey_RightArrow] = GLFW_KEY_RIGHT;
  io.KeyMap[ImGuiKey_UpArrow] = GLFW_KEY_UP;
  io.KeyMap[ImGuiKey_DownArrow] = GLFW_KEY_DOWN;
  io.KeyMap[ImGuiKey_PageUp] = GLFW_KEY_PAGE_UP;
  io.KeyMap[ImGuiKey_PageDown] = GLFW_KEY_PAGE_DOWN;
  io.KeyMap[ImGuiKey_Home] = GLFW_KEY_HOME;
  io.KeyMap[ImGuiKey_End] = GLFW_KEY_END;
  io.KeyMap[ImGuiKey_Insert] = GLFW_KEY_INSERT;
  io.KeyMap[ImGuiKey_Delete] = GLFW_KEY_DELETE;
  io.KeyMap[ImGuiKey_Backspace] = GLFW_KEY_BACKSPACE;
  io.KeyMap[ImGuiKey_Space] = GLFW_KEY_SPACE;
  io.KeyMap[ImGuiKey_Enter] = GLFW_KEY_ENTER;
  io.KeyMap[ImGuiKey_Escape] = GLFW_KEY_ESCAPE;
  io.KeyMap[ImGuiKey_KeyPadEnter] = GLFW_KEY_KP_ENTER;
  io.KeyMap[ImGuiKey_A] = GLFW_KEY_A;
  io.KeyMap[ImGuiKey_C] = GLFW_KEY_C;
  io.KeyMap[ImGuiKey_V] = GLFW_KEY_V;
  io.KeyMap[ImGuiKey_X] = GLFW_KEY_X;
  io.KeyMap[ImGuiKey_Y] = GLFW_KEY_Y;
  io.KeyMap[ImGuiKey_Z] = GLFW_KEY_Z;
}

pipeline::Pipeline guiPipeline() {
  pipeline::PipelineOptions options;
  options.save_after_each_step = false;  // the operator saves (Ctrl+S)
  return pipeline::Pipeline(pipeline::StepRegistry::standard(), options);
}

}  // namespace

GuiApp::GuiApp(GlContext& context, GuiPlatform platform) : GuiApp(context, platform, guiPipeline()) {}

GuiApp::GuiApp(GlContext& context, GuiPlatform platform, pipeline::Pipeline pipeline)
    : context_(context), platform_(platform), jobs_(std::make_unique<JobRunner>(std::move(pipeline))),
      editor_(std::make_unique<MapEditor>()) {
  context_.makeCurrent();
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;  // the same layout every start (and in tests)
  ImGui::StyleColorsDark();
  if (platform_ == GuiPlatform::Glfw) {
    auto* window = dynamic_cast<GlfwWindowContext*>(&context_);
    if (!window) throw GlContextError("GuiPlatform::Glfw needs a GLFW window context");
    ImGui_ImplGlfw_InitForOpenGL(window->window(), true);
  } else {
    io.BackendPlatformName = "mapstation-headless";
    mapKeysLikeGlfw(io);
  }
  if (!ImGui_ImplOpenGL3_Init("#version 330 core")) throw GlContextError("the ImGui OpenGL 3 backend did not start");
  renderer_ = std::make_unique<Renderer>();
  gl_description_ = context_.description();
  state_.addLog(LogLevel::Info, "MapStation GUI on " + gl_description_);
  const auto& registry = jobs_->pipeline().registry();
  std::string missing;
  for (const auto& step : registry.names()) {
    if (!registry.isImplemented(step)) missing += (missing.empty() ? "" : ", ") + step;
  }
  if (!missing.empty()) state_.addLog(LogLevel::Info, "steps not built yet: " + missing);
}

GuiApp::~GuiApp() {
  autosaver_.wait();  // a torn autosave is impossible (atomic rename), but finish it anyway
  aligner_.cancel();
  aligner_.wait();
  jobs_->cancel();
  jobs_->wait();
  loader_.cancel();
  loader_.wait();
  context_.makeCurrent();
  renderer_.reset();
  ImGui_ImplOpenGL3_Shutdown();
  if (platform_ == GuiPlatform::Glfw) ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
}

bool GuiApp::openSession(const std::filesystem::path& folder) {
  session::Session loaded;
  try {
    loaded = session::loadSession(folder);
  } catch (const std::exception& e) {
    state_.addLog(LogLevel::Error, std::string("cannot open the session: ") + e.what());
    return false;
  }
  adoptOpened(std::move(loaded));
  return true;
}

void GuiApp::adoptOpened(session::Session loaded) {
  setSession(std::move(loaded));
  rememberRecent(state_, session_.folder.string());
  state_.open_path = session_.folder.string();
  state_.addLog(LogLevel::Info, "opened " + session_.folder.string() + " (" + std::to_string(session_.scans.size()) + " scans)");
  try {
    offerRecovery();
  } catch (const std::exception& e) {
    state_.addLog(LogLevel::Warning, std::string("cannot look at the autosave: ") + e.what());
  }
}

void GuiApp::setSession(session::Session session) {
  loader_.cancel();
  loader_.wait();
  jobs_->cancel();
  jobs_->wait();
  jobs_->takeFinished();  // a result for the old session is dropped
  document_.reset(std::move(session));  // a fresh undo history, clean
  has_session_ = true;
  files_ = SessionFiles();
  state_.selected_loop.reset();
  state_.selected_scan.reset();
  state_.adding_loop = false;
  state_.options_text.clear();
  state_.request_frame = true;
  clouds_.clear();
  // Revisions and layer keys start again at 0: nothing cached for the old session may match.
  scene_cache_.clear();
  renderer_->clearCaches();
  editor_->reset();
  decorated_ = Scene();
  decorated_points_ = ~0ull;
  recover_possible_ = false;
  state_.close_prompt = state_.recover_prompt = false;
  state_.grid_step_prompt.clear();
  state_.open_after_prompt.clear();
  dirty_timing_ = false;
  startLoadingClouds();
}

bool GuiApp::hasUnsavedChanges() const {
  return has_session_ && (document_.hasUnsavedChanges() || editor_->stroking());
}

bool GuiApp::gridHasUnsavedEdits() const {
  const auto& d = session_.on_disk;
  const bool edited = session_.grid_data && (d.grid_revision != session_.revisions.grid || d.grid_map != session_.grid_map);
  return has_session_ && (edited || editor_->stroking());
}

void GuiApp::startStep(const std::string& step) {
  const std::string why = jobs_->start(step, session_);
  state_.addLog(why.empty() ? LogLevel::Info : LogLevel::Error, why.empty() ? "started " + step : why);
}

bool GuiApp::saveTo(const std::optional<std::filesystem::path>& folder) {
  if (!has_session_) return false;
  try {
    editor_->cancelStroke();
    // An autosave being written would come back after the save removes it: finish it first.
    autosaver_.wait();
    autosaver_.takeFinished();
    autosave_result_.reset();
    const bool grid_written = gridHasUnsavedEdits() || (folder && session_.grid_data);
    if (folder) {
      document_.saveAs(*folder);  // the grid, the plan and session.json, staged then renamed
    } else {
      document_.save();
    }
    dirty_timing_ = false;
    if (folder) rememberRecent(state_, session_.folder.string());
    const std::string grid_note = grid_written ? " and its grid map " + session_.grid_map + " (" +
                                                     std::to_string(session_.grid_data->nogo.count()) + " no-go cells)"
                                               : "";
    state_.addLog(LogLevel::Info, std::string(folder ? "saved as " : "saved ") + session_.folder.string() + grid_note);
    return true;
  } catch (const std::exception& e) {
    state_.addLog(LogLevel::Error, std::string("save failed: ") + e.what());
    return false;
  }
}

void GuiApp::startLoadingClouds() {
  // The worker reads its own copy: the UI goes on editing the session meanwhile.
  auto snapshot = std::make_shared<const session::Session>(session_);
  loader_.start("loading scans", [this, snapshot](pipeline::Progress& progress) {
    DisplayCloudOptions options;  // 10 cm display voxels
    clouds_.loadMissing(*snapshot, options, progress);
  });
}

void GuiApp::pollJobs() {
  pollAlign();
  collectIterationCosts(*jobs_, state_);  // every cost of a running posegraph, before its result is taken
  if (loader_.takeFinished()) {
    for (const auto& e : clouds_.errors()) state_.addLog(LogLevel::Warning, e);
    if (!loader_.error().empty() && loader_.error() != "cancelled") state_.addLog(LogLevel::Error, "loading scans: " + loader_.error());
    state_.addLog(LogLevel::Info, std::to_string(clouds_.size()) + " scans loaded for display");
    state_.request_frame = true;
  }
  if (auto finished = jobs_->takeFinished()) {
    const auto& o = finished->outcome;
    state_.last_summary[o.name] = o.status == pipeline::StepStatus::Succeeded ? o.summary.text : o.message;
    state_.last_figures[o.name] = o.summary.figures;
    // Before/after: the trajectory an optimisation is about to replace.
    const bool moves_poses = (o.name == "posegraph" || o.name == "refine") && finished->command;
    auto before = moves_poses ? trajectoryPositions(session_) : nullptr;
    const std::string refused = applyFinishedStep(session_, stack_, *finished);
    if (refused.empty() && before) {
      state_.before_positions = std::move(before);
      state_.before_step = o.name;
    }
    if (refused.empty()) {
      char seconds[32];
      std::snprintf(seconds, sizeof seconds, "%.1f s", o.seconds);
      state_.addLog(LogLevel::Info, o.name + " done in " + seconds + ": " + o.summary.text);
    } else {
      state_.addLog(o.status == pipeline::StepStatus::Cancelled ? LogLevel::Warning : LogLevel::Error, refused);
    }
  }
}

void GuiApp::startAlign(session::LoopId id) {
  const session::LoopClosure* loop = session_.findLoop(id);
  if (!loop || aligner_.running()) return;
  auto snapshot = std::make_shared<const session::Session>(session_);
  align_inputs_ = session_.revisions;
  const session::LoopClosure start = *loop;
  aligner_.start("align loop " + std::to_string(id), [this, snapshot, start](pipeline::Progress& progress) {
    progress.report(0.1, "reading the two scans");
    auto read = [&](session::ScanId scan) {
      const session::Scan* found = snapshot->findScan(scan);
      if (!found) throw std::runtime_error("loop " + std::to_string(start.id) + " names unknown scan " + std::to_string(scan));
      return io::readPointCloud(snapshot->resolve(found->file)).points;
    };
    const auto target = read(start.from), source = read(start.to);
    pipeline::throwIfCancelled(progress);
    progress.report(0.4, "point-to-plane ICP");
    const registration::RegistrationResult r =
        registration::registerClouds(source, target, start.measurement, registration::RegistrationOptions{});
    std::lock_guard<std::mutex> lock(align_mutex_);
    if (!r.usable()) {
      align_message_ = "align loop " + std::to_string(start.id) + ": " + r.summary();
      return;
    }
    session::LoopClosure out = start;
    out.measurement = r.T_target_source;
    out.fitness = std::clamp(r.fitness, 0.0, 1.0);
    out.inlier_rmse = r.inlier_rmse;
    out.method = r.method;
    aligned_ = out;
    align_message_ = r.summary();
  });
}

void GuiApp::pollAlign() {
  if (!aligner_.takeFinished()) return;
  aligner_.wait();
  std::lock_guard<std::mutex> lock(align_mutex_);
  if (!aligner_.error().empty()) state_.addLog(LogLevel::Error, "align: " + aligner_.error());
  if (aligned_) {
    if (!sameRevisions(align_inputs_, session_.revisions)) {
      state_.addLog(LogLevel::Error, "the session changed while aligning; the result was not applied (align again)");
    } else {
      // One patch replacing the loop list: one undo for the whole alignment.
      session::SessionPatch patch;
      patch.loop_closures = session_.loop_closures;
      for (auto& l : *patch.loop_closures) {
        if (l.id == aligned_->id) l = *aligned_;
      }
      try {
        stack_.push(session_, session::makePatchCommand("align loop " + std::to_string(aligned_->id), std::move(patch)));
        state_.addLog(LogLevel::Info, "aligned loop " + std::to_string(aligned_->id) + ": " + align_message_);
      } catch (const std::exception& e) {
        state_.addLog(LogLevel::Error, "align loop " + std::to_string(aligned_->id) + ": " + e.what());
      }
    }
  } else if (!align_message_.empty()) {
    state_.addLog(LogLevel::Warning, align_message_);
  }
  aligned_.reset();
  align_message_.clear();
}

void GuiApp::apply(UiCommands& commands) {
  if (commands.align_loop) startAlign(*commands.align_loop);
  for (auto& edit : commands.edits) {
    const std::string label = edit->label();
    try {
      stack_.push(session_, std::move(edit));
      state_.addLog(LogLevel::Info, label);
    } catch (const std::exception& e) {
      state_.addLog(LogLevel::Error, label + ": " + e.what());
    }
  }
  if (commands.undo || commands.redo) editor_->cancelStroke();  // its live cells are not a command yet
  try {
    if (commands.undo && stack_.canUndo()) {
      state_.addLog(LogLevel::Info, "undo " + stack_.undoLabel());
      stack_.undo(session_);
    }
    if (commands.redo && stack_.canRedo()) {
      state_.addLog(LogLevel::Info, "redo " + stack_.redoLabel());
      stack_.redo(session_);
    }
  } catch (const std::exception& e) {
    state_.addLog(LogLevel::Error, std::string(commands.undo ? "undo" : "redo") + " refused: " + e.what());
  }
  if (commands.undo || commands.redo || !commands.edits.empty()) state_.options_text.clear();  // show the settings in force
  if (commands.cancel_job) jobs_->cancel();
  // The steps read the session's grid, unsaved edits included (flatten's result is undoable).
  for (const auto& step : commands.run_steps) startStep(step);
  answerGridStepPrompt(commands.grid_step_choice);
  if (commands.save && has_session_) saveTo(std::nullopt);
  if (commands.save_as && has_session_) saveTo(*commands.save_as);
  switch (commands.recover_choice) {
    case PromptChoice::Recover: recover(); break;
    case PromptChoice::Discard:
      discardAutosaves(session_.folder);
      state_.addLog(LogLevel::Info, "autosave discarded");
      break;
    case PromptChoice::Later: state_.addLog(LogLevel::Info, "autosave kept; it is offered again when the session is opened"); break;
    default: break;
  }
  answerClosePrompt(commands.close_choice);
  if (commands.open) requestOpen(*commands.open);
  if (commands.quit) requestClose();
}

void GuiApp::captureWindow(int w, int h) {
  const char* env = std::getenv("MAPSTATION_CAPTURE");
  const std::filesystem::path file = env && *env ? env : "mapstation-window.png";
  std::vector<std::uint8_t> rows(static_cast<std::size_t>(w) * h * 4), image(rows.size());
  glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
  if (platform_ == GuiPlatform::Glfw) glReadBuffer(GL_BACK);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, rows.data());
  const std::size_t stride = static_cast<std::size_t>(w) * 4;
  for (int y = 0; y < h; ++y) {
    std::copy_n(rows.begin() + static_cast<std::ptrdiff_t>((h - 1 - y) * stride), stride,
                image.begin() + static_cast<std::ptrdiff_t>(y * stride));
  }
  for (std::size_t i = 3; i < image.size(); i += 4) image[i] = 255;  // the window has no transparency
  try {
    writePng(file, w, h, image);
    state_.addLog(LogLevel::Info, "window saved as " + file.string());
  } catch (const std::exception& e) {
    state_.addLog(LogLevel::Error, e.what());
  }
}

void GuiApp::frame() {
  const auto start = std::chrono::steady_clock::now();
  context_.makeCurrent();
  const int w = context_.width(), h = context_.height();
  pollJobs();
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

  UiCommands commands;
  {
    static const session::Session kNoSession;
    const session::Session& s = has_session_ ? session_ : kNoSession;
    PanelContext ctx{s, has_session_, stack_, jobs_->pipeline().registry()};
    ctx.job = jobs_->progress();
    ctx.loading = loader_.progress();
    ctx.clouds_loaded = clouds_.size();
    ctx.gl_description = gl_description_;
    ctx.frame_ms = frame_ms_;
    ctx.points_drawn = stats_.points_drawn;
    ctx.points_total = stats_.points_total;
    ctx.can_align = true;
    ctx.align = aligner_.progress();
    ctx.files = has_session_ ? &files_ : nullptr;
    handleShortcuts(ctx, state_, commands);
    drawMainPanel(ctx, state_, commands);
    // With a grid tool the left button edits the grid (MapEditor); otherwise it orbits and picks.
    const bool editing = has_session_ && editor_->grid() && state_.editor.tool != GridTool::Navigate;
    if (has_session_) editor_->handleInput(session_, stack_, camera_, w, h, state_, io.WantCaptureMouse, io.WantCaptureKeyboard);
    if (has_session_ && !editing && !io.WantCaptureMouse) handleMapViewInput(session_, *renderer_, camera_, state_, commands);
  }
  ImGui::Render();

  static const Scene kNoScene;
  const Scene* scene = &kNoScene;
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
    applyStepViewOptions(state_, options);  // ghost trajectory, correction reference, robot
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
  }
  if (state_.request_top_view) {
    camera_.topView();
    state_.request_top_view = false;
    state_.request_frame = true;
  }
  if (state_.request_frame && !scene->bounds().isEmpty()) {
    camera_ = defaultCamera(state_.view, *scene, w, h);
    state_.request_frame = false;
  }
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
  renderer_->blitToDefaultFramebuffer(w, h);
  glViewport(0, 0, w, h);
  ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
  if (commands.capture) captureWindow(w, h);
  apply(commands);
  autosaveTick();
  frame_ms_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

int runGuiWindow(const std::optional<std::filesystem::path>& session_folder) {
  std::unique_ptr<GlfwWindowContext> window;
  try {
    window = std::make_unique<GlfwWindowContext>(1600, 900, "MapStation");
  } catch (const GlContextError& e) {
    std::cerr << "mapstation: cannot open the GUI: " << e.what()
              << "\n  (without a display use `mapstation --batch SESSION` or `mapstation --screenshot OUT.png SESSION`)\n";
    return 1;
  }
  GuiApp app(*window, GuiPlatform::Glfw);
  if (session_folder && !app.openSession(*session_folder)) {
    std::cerr << "mapstation: " << app.state().log.back().text << "\n";
  }
  while (!app.wantsQuit()) {
    glfwPollEvents();
    if (glfwWindowShouldClose(window->window())) {
      // The close button asks first when there are unsaved changes ("Save changes?").
      glfwSetWindowShouldClose(window->window(), GLFW_FALSE);
      app.requestClose();
      if (app.wantsQuit()) break;
    }
    app.frame();
    glfwSwapBuffers(window->window());
  }
  return 0;
}

}  // namespace mapstation::gui
