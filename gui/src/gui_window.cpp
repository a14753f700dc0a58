// The GUI in a window: GLFW + ImGui until closed. While nothing changes and no job runs
// (GuiApp::wantsToWait) the loop sleeps in glfwWaitEventsTimeout instead of drawing frames that
// would look the same: an idle window costs next to no CPU. The timeout keeps the timers going
// (autosave) without any event.
#include <iostream>
#include <memory>

#include "gl_functions.hpp"
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include "mapstation/gui/gui_app.hpp"

namespace mapstation::gui {
namespace {
constexpr double kIdleWaitSeconds = 1.0;  // a frame a second at rest: the autosave timer still ticks
}  // namespace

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
    if (app.wantsToWait()) {
      glfwWaitEventsTimeout(kIdleWaitSeconds);
    } else {
      glfwPollEvents();
    }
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
