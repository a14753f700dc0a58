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

#include "mapstation/gui/map_view.hpp"
#include "mapstation/gui/panels.hpp"
#include "mapstation/gui/png_image.hpp"
#include "mapstation/io/point_cloud_io.hpp"
#ifdef MAPSTATION_HAVE_REGISTRATION
#include "mapstation/registration/register_clouds.hpp"
#endif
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
    : context_(context), platform_(platform), jobs_(std::make_unique<JobRunner>(std::move(pipeline))) {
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
  try {
    session::Session loaded = session::loadSession(folder);
    setSession(std::move(loaded));
    rememberRecent(state_, session_.folder.string());
    state_.open_path = session_.folder.string();
    state_.addLog(LogLevel::Info, "opened " + session_.folder.string() + " (" + std::to_string(session_.scans.size()) + " scans)");
    return true;
  } catch (const std::exception& e) {
    state_.addLog(LogLevel::Error, std::string("cannot open the session: ") + e.what());
    return false;
  }
}

void GuiApp::setSession(session::Session session) {
  loader_.cancel();
  loader_.wait();
  jobs_->cancel();
  jobs_->wait();
  jobs_->takeFinished();  // a result for the old session is dropped
  session_ = std::move(session);
  has_session_ = true;
  stack_ = session::CommandStack();
  files_ = SessionFiles();
  state_.selected_loop.reset();
  state_.selected_scan.reset();
  state_.adding_loop = false;
  state_.options_text.clear();
  state_.request_frame = true;
  clouds_.clear();
  startLoadingClouds();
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
    const std::string refused = applyFinishedStep(session_, stack_, *finished);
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
#ifdef MAPSTATION_HAVE_REGISTRATION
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
#endif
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
  if (commands.undo && stack_.canUndo()) {
    state_.addLog(LogLevel::Info, "undo " + stack_.undoLabel());
    stack_.undo(session_);
  }
  if (commands.redo && stack_.canRedo()) {
    state_.addLog(LogLevel::Info, "redo " + stack_.redoLabel());
    stack_.redo(session_);
  }
  if (commands.undo || commands.redo || !commands.edits.empty()) state_.options_text.clear();  // show the settings in force
  if (commands.cancel_job) jobs_->cancel();
  for (const auto& step : commands.run_steps) {
    const std::string why = jobs_->start(step, session_);
    state_.addLog(why.empty() ? LogLevel::Info : LogLevel::Error, why.empty() ? "started " + step : why);
  }
  try {
    if (commands.save && has_session_) {
      session::saveSession(session_);
      stack_.markClean();
      state_.addLog(LogLevel::Info, "saved " + session_.folder.string());
    }
    if (commands.save_as && has_session_) {
      std::filesystem::create_directories(*commands.save_as);
      session::saveSession(session_, *commands.save_as);
      stack_.markClean();
      rememberRecent(state_, session_.folder.string());
      state_.addLog(LogLevel::Info, "saved as " + session_.folder.string());
    }
  } catch (const std::exception& e) {
    state_.addLog(LogLevel::Error, std::string("save failed: ") + e.what());
  }
  if (commands.open) openSession(*commands.open);
  if (commands.quit) quit_ = true;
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
#ifdef MAPSTATION_HAVE_REGISTRATION
    ctx.can_align = true;
#endif
    ctx.align = aligner_.progress();
    handleShortcuts(ctx, state_, commands);
    drawMainPanel(ctx, state_, commands);
    if (has_session_ && !io.WantCaptureMouse) handleMapViewInput(session_, *renderer_, camera_, state_, commands);
  }
  ImGui::Render();

  Scene scene;
  if (has_session_) {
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
    scene = buildScene(session_, clouds_, files_, options);
  }
  if (state_.request_top_view) {
    camera_.topView();
    state_.request_top_view = false;
    state_.request_frame = true;
  }
  if (state_.request_frame && !scene.bounds().isEmpty()) {
    camera_ = defaultCamera(state_.view, scene, w, h);
    state_.request_frame = false;
  }
  stats_ = renderer_->render(scene, camera_, w, h);
  renderer_->blitToDefaultFramebuffer(w, h);
  glViewport(0, 0, w, h);
  ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
  if (commands.capture) captureWindow(w, h);
  apply(commands);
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
  while (!glfwWindowShouldClose(window->window()) && !app.wantsQuit()) {
    glfwPollEvents();
    app.frame();
    glfwSwapBuffers(window->window());
  }
  return 0;
}

}  // namespace mapstation::gui
