#pragma once
// The GUI application: one session, its undo stack, the job runner, the display clouds, the
// renderer, the camera and the panels. frame() draws one frame into the current context and then
// applies what the panels asked for. With GuiPlatform::Headless it runs on an OSMesa buffer with
// input set by the caller (ImGui 1.86: io.MousePos, io.MouseDown[], io.KeysDown[]), which is how
// the interaction tests drive it.
#include <array>
#include <chrono>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>

#include "mapstation/gui/camera.hpp"
#include "mapstation/gui/display_clouds.hpp"
#include "mapstation/gui/gl_context.hpp"
#include "mapstation/gui/job_runner.hpp"
#include "mapstation/gui/panel_state.hpp"
#include "mapstation/gui/renderer.hpp"
#include "mapstation/gui/session_scene.hpp"
#include "mapstation/session/command.hpp"
#include "mapstation/session/session_document.hpp"
#include "mapstation/session/session.hpp"

namespace mapstation::gui {

enum class GuiPlatform { Glfw, Headless };

class MapEditor;
class CropTool;  // select and crop (crop_tool.hpp)

class GuiApp {
 public:
  // `context` must be current and outlive the app; for Glfw it must be a GlfwWindowContext.
  GuiApp(GlContext& context, GuiPlatform platform, pipeline::Pipeline pipeline);
  GuiApp(GlContext& context, GuiPlatform platform);
  ~GuiApp();
  GuiApp(const GuiApp&) = delete;
  GuiApp& operator=(const GuiApp&) = delete;

  // Loads a session folder (errors go to the log and leave the current session open).
  bool openSession(const std::filesystem::path& folder);
  // What the Session panel's Open and recent list do: opens at once when everything is saved,
  // else asks first with the "Save changes?" prompt (Save then open, Discard then open, Cancel).
  void requestOpen(const std::filesystem::path& folder);
  // Takes a session already in memory (tests); clears undo history and display clouds.
  void setSession(session::Session session);

  void frame();  // one frame: panels, 3D view, commands
  // A key event (GLFW key numbers and GLFW_PRESS / GLFW_RELEASE / GLFW_REPEAT, GLFW_MOD_* bits).
  // Presses are queued for the next frame's shortcuts, so a tap that goes down and up between
  // two frames still counts (the key state ImGui 1.86 reads at frame time would miss it). The
  // window's key callback calls it; the headless tests call it directly.
  void onKey(int key, int action, int mods);
  // True when the last frames changed nothing (no input, no job or loading running, no
  // animation, the 3D view kept): the window then waits for events instead of drawing.
  bool wantsToWait() const;
  bool wantsQuit() const { return quit_; }
  // The window's close button, Ctrl+Q and the menu: quits at once when everything is saved,
  // else opens the "Save changes?" prompt (Save / Discard / Cancel).
  void requestClose();
  // The CommandStack is not at its saved position, a recovered autosave is not saved yet, or a
  // brush stroke is in progress.
  bool hasUnsavedChanges() const;
  // The session's grid changed since it was read or saved (or a stroke is in progress). Steps see
  // the edits (the grid is the session's), so nothing asks about them before a run.
  bool gridHasUnsavedEdits() const;
  // The grid editor (Map panel): the stroke in progress over the session's grid.
  MapEditor& mapEditor() { return *editor_; }
  // The Crop tool (select and crop): its box selection and highlight.
  CropTool& cropTool() { return *crop_; }
  // Autosave: every state().autosave_seconds of unsaved edits the session goes to
  // session.autosave.json (an edited grid beside it) on a worker thread (SessionDocument).
  BackgroundTask& autosaver() { return autosaver_; }
  using Clock = std::function<std::chrono::steady_clock::time_point()>;
  void setClock(Clock clock) { clock_ = std::move(clock); }  // tests

  bool hasSession() const { return has_session_; }
  session::Session& session() { return session_; }
  const session::CommandStack& stack() const { return stack_; }
  PanelState& state() { return state_; }
  JobRunner& jobs() { return *jobs_; }
  OrbitCamera& camera() { return camera_; }
  const Renderer& renderer() const { return *renderer_; }
  const DisplayCloudCache& clouds() const { return clouds_; }
  BackgroundTask& cloudLoader() { return loader_; }
  BackgroundTask& exporter() { return exporter_; }  // the Export panel's job
  const FrameStats& lastFrame() const { return stats_; }
  double lastFrameMs() const { return frame_ms_; }
  // The 3D render of the last frame that moved the camera, waited for (ms), and the budget it
  // adapted to (0: full).
  double lastMovingRenderMs() const { return render_ms_; }
  std::size_t movingBudget() const { return moving_budget_.cap(); }
  const SceneCache& sceneCache() const { return scene_cache_; }

 private:
  // The steps of frame(), in order.
  void pollJobs();
  void beginImGuiFrame(int width, int height);
  UiCommands drawPanelsAndTakeInput(int width, int height);
  const Scene& sceneForFrame();
  void applyCameraRequests(const Scene& scene, int width, int height);
  void renderMapView(const Scene& scene, int width, int height);
  void present(int width, int height);
  void apply(UiCommands& commands);
  void noteIdle(const UiCommands& commands);

  void startLoadingClouds();
  void captureWindow(int width, int height);
  bool saveTo(const std::optional<std::filesystem::path>& folder);  // grid first, then session.json
  void adoptOpened(session::Session loaded);  // openSession after the read
  void startStep(const std::string& step, const nlohmann::json& run_options = nlohmann::json::object());
  void answerClosePrompt(PromptChoice choice);
  // A session.json that cannot be read beside a readable session.json.bak (#18).
  void offerBackup(const std::filesystem::path& folder, const std::string& error);
  void answerBackupPrompt(PromptChoice choice);
  void autosaveTick();
  void discardAutosaves(const std::filesystem::path& folder);
  void offerRecovery();
  void recover();

  GlContext& context_;
  GuiPlatform platform_;
  // The open session, its undo history, save, autosave and recovery (core/session).
  session::SessionDocument document_;
  session::Session& session_ = document_.session();
  bool has_session_ = false;
  session::CommandStack& stack_ = document_.stack();
  std::unique_ptr<JobRunner> jobs_;
  DisplayCloudCache clouds_;
  BackgroundTask loader_;
  SessionFiles files_;
  SceneCache scene_cache_;
  PanelState state_;
  OrbitCamera camera_;
  std::unique_ptr<Renderer> renderer_;
  BackgroundTask exporter_;  // Export panel: one export at a time, on a snapshot
  FrameStats stats_;
  double frame_ms_ = 0.0;
  // The camera of the last frame (the view moved when this frame's differs) and the adaptive
  // point budget while it moves (0: the full budget).
  // (Plain floats, not an Eigen matrix: GuiApp's layout must not depend on a TU's alignment flags.)
  std::optional<std::array<float, 16>> last_view_;
  MovingBudget moving_budget_;
  double render_ms_ = 0.0;  // the last measured 3D render while moving (glFinish'ed)
  bool quit_ = false;
  std::string gl_description_;
  std::unique_ptr<MapEditor> editor_;
  std::unique_ptr<CropTool> crop_;  // select and crop
  Scene decorated_;  // the cached scene with the editor's grid layer (edits, no-go tint) and overlays
  std::uint64_t decorated_points_ = ~0ull;  // scene_cache_.builds() its points were copied at
  BackgroundTask autosaver_;
  std::shared_ptr<std::string> autosave_result_;
  Clock clock_ = [] { return std::chrono::steady_clock::now(); };
  bool dirty_timing_ = false;
  std::chrono::steady_clock::time_point dirty_since_{};
  bool recover_possible_ = false;  // what the open prompt offers can be recovered
  std::vector<KeyPress> key_presses_;  // onKey's presses since the last frame
  LoopWorkbenchView workbench_view_;   // loop workbench (#18): its scene and the camera it restores
  int quiet_frames_ = 0;               // frames in a row that changed nothing (wantsToWait)
  bool press_on_legend_ = false;       // the mouse went down on the legend: not the map's until released
};

// The window: GLFW + ImGui until closed. Returns the exit code (1 when no window could be opened,
// with the reason on stderr).
int runGuiWindow(const std::optional<std::filesystem::path>& session_folder);

}  // namespace mapstation::gui
