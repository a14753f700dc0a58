#include "mapstation/gui/gui_app.hpp"

#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>

#include "gl_functions.hpp"
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <chrono>
#include <cstdio>
#include <stdexcept>
#include <utility>

#include "headless_keys.hpp"
#include "mapstation/gui/crop_tool.hpp"
#include "mapstation/gui/map_editor.hpp"
#include "mapstation/gui/panels.hpp"
#include "mapstation/gui/step_panels.hpp"

namespace mapstation::gui {
namespace {

pipeline::Pipeline guiPipeline() {
  pipeline::PipelineOptions options;
  options.save_after_each_step = false;  // the operator saves (Ctrl+S)
  return pipeline::Pipeline(pipeline::StepRegistry::standard(), options);
}

}  // namespace

GuiApp::GuiApp(GlContext& context, GuiPlatform platform) : GuiApp(context, platform, guiPipeline()) {}

GuiApp::GuiApp(GlContext& context, GuiPlatform platform, pipeline::Pipeline pipeline)
    : context_(context), platform_(platform), jobs_(std::make_unique<JobRunner>(std::move(pipeline))),
      editor_(std::make_unique<MapEditor>()), crop_(std::make_unique<CropTool>()) {
  context_.makeCurrent();
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;  // the same layout every start (and in tests)
  ImGui::StyleColorsDark();
  if (platform_ == GuiPlatform::Glfw) {
    auto* window = dynamic_cast<GlfwWindowContext*>(&context_);
    if (!window) throw GlContextError("GuiPlatform::Glfw needs a GLFW window context");
    // Ours first: ImGui's backend chains to the callback installed before it.
    forwardKeyEvents(window->window(), this);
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
    offerBackup(folder, e.what());  // its session.json.bak, when that one reads (#18)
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
  state_.workbench = LoopWorkbenchState{};  // loop workbench (#18): closed with the old session
  state_.options_text.clear();
  setMeasureActive(state_.measure, false);  // Measure and scan visibility (#18) belong to the old session
  state_.scan_visibility.showAll();
  state_.request_frame = true;
  clouds_.clear();
  // Revisions and layer keys start again at 0: nothing cached for the old session may match.
  scene_cache_.clear();
  renderer_->clearCaches();
  editor_->reset();
  crop_->reset();  // select and crop
  state_.crop = CropUi();
  decorated_ = Scene();
  decorated_points_ = ~0ull;
  recover_possible_ = false;
  state_.close_prompt = state_.recover_prompt = false;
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

void GuiApp::startStep(const std::string& step, const nlohmann::json& run_options) {
  const std::string why = jobs_->start(step, session_, run_options);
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
  collectIterationCosts(*jobs_, state_);  // every cost of a running posegraph, before its result is taken
  pollExport(exporter_, state_);  // Export panel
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

void GuiApp::apply(UiCommands& commands) {
  if (commands.align_loop) startStep("align", {{"loop", *commands.align_loop}});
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
  if (commands.save && has_session_) saveTo(std::nullopt);
  if (commands.save_as && has_session_) saveTo(*commands.save_as);
  if (commands.export_request && has_session_) startExport(exporter_, session_, *commands.export_request, state_);  // Export panel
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
  answerBackupPrompt(commands.backup_choice);  // #18
  if (commands.open) requestOpen(*commands.open);
  if (commands.quit) requestClose();
}

void GuiApp::frame() {
  const auto start = std::chrono::steady_clock::now();
  context_.makeCurrent();
  const int w = context_.width(), h = context_.height();
  pollJobs();
  beginImGuiFrame(w, h);
  UiCommands commands = drawPanelsAndTakeInput(w, h);
  const Scene& scene = sceneForFrame();
  applyCameraRequests(scene, w, h);
  renderMapView(scene, w, h);
  present(w, h);
  if (commands.capture) captureWindow(w, h);
  noteIdle(commands);
  apply(commands);
  autosaveTick();
  frame_ms_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace mapstation::gui
