#pragma once
// Keys for both platforms. Headless, ImGui's named keys are mapped onto GLFW's numbers as the
// GLFW backend does, so io.KeysDown[] has the same indices in both. In a window, GLFW's key
// events go to GuiApp::onKey (queued for the shortcuts) before ImGui's backend sees them.
struct ImGuiIO;
struct GLFWwindow;

namespace mapstation::gui {

class GuiApp;

void mapKeysLikeGlfw(ImGuiIO& io);

// Installs a key callback that hands every event to app.onKey(); call it before
// ImGui_ImplGlfw_InitForOpenGL(window, true), which chains to it.
void forwardKeyEvents(GLFWwindow* window, GuiApp* app);

}  // namespace mapstation::gui
