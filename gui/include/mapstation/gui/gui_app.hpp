#pragma once
// The GUI application: one session, its undo stack, the job runner, the display clouds, the
// renderer, the camera and the panels. frame() draws one frame into the current context and then
// applies what the panels asked for. With GuiPlatform::Headless it runs on an OSMesa buffer with
// input set by the caller (ImGui 1.86: io.MousePos, io.MouseDown[], io.KeysDown[]), which is how
// the interaction tests drive it.
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>

#include "mapstation/gui/camera.hpp"
#include "mapstation/gui/display_clouds.hpp"
#include "mapstation/gui/gl_context.hpp"
#include "mapstation/gui/job_runner.hpp"
#include "mapstation/gui/panel_state.hpp"
#include "mapstation/gui/renderer.hpp"
#include "mapstation/gui/session_scene.hpp"
#include "mapstation/session/command.hpp"
#include "mapstation/session/session.hpp"

namespace mapstation::gui {

enum class GuiPlatform { Glfw, Headless };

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
  // Takes a session already in memory (tests); clears undo history and display clouds.
  void setSession(session::Session session);

  void frame();  // one frame: panels, 3D view, commands
  bool wantsQuit() const { return quit_; }

  bool hasSession() const { return has_session_; }
  session::Session& session() { return session_; }
  const session::CommandStack& stack() const { return stack_; }
  PanelState& state() { return state_; }
  JobRunner& jobs() { return *jobs_; }
  OrbitCamera& camera() { return camera_; }
  const Renderer& renderer() const { return *renderer_; }
  const DisplayCloudCache& clouds() const { return clouds_; }
  BackgroundTask& cloudLoader() { return loader_; }
  const FrameStats& lastFrame() const { return stats_; }
  double lastFrameMs() const { return frame_ms_; }

 private:
  void pollJobs();
  void apply(UiCommands& commands);
  void startLoadingClouds();
  void captureWindow(int width, int height);
  void startAlign(session::LoopId id);
  void pollAlign();

  GlContext& context_;
  GuiPlatform platform_;
  session::Session session_;
  bool has_session_ = false;
  session::CommandStack stack_;
  std::unique_ptr<JobRunner> jobs_;
  DisplayCloudCache clouds_;
  BackgroundTask loader_;
  BackgroundTask aligner_;  // Align: one loop pair re-registered
  std::mutex align_mutex_;
  std::optional<session::LoopClosure> aligned_;
  session::Revisions align_inputs_;
  std::string align_message_;
  SessionFiles files_;
  PanelState state_;
  OrbitCamera camera_;
  std::unique_ptr<Renderer> renderer_;
  FrameStats stats_;
  double frame_ms_ = 0.0;
  bool quit_ = false;
  std::string gl_description_;
};

// The window: GLFW + ImGui until closed. Returns the exit code (1 when no window could be opened,
// with the reason on stderr).
int runGuiWindow(const std::optional<std::filesystem::path>& session_folder);

}  // namespace mapstation::gui
