#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <cstdlib>

#include "gl_functions.hpp"
#include "mapstation/gui/gl_context.hpp"

namespace mapstation::gui {
namespace {

std::string& lastGlfwError() {
  static std::string text;
  return text;
}

void onGlfwError(int code, const char* text) { lastGlfwError() = text ? text : "unknown GLFW error"; }

void* glfwProc(const char* name) { return reinterpret_cast<void*>(glfwGetProcAddress(name)); }

}  // namespace

bool displayAvailable() {
  const char* x = std::getenv("DISPLAY");
  const char* wayland = std::getenv("WAYLAND_DISPLAY");
  return (x && *x) || (wayland && *wayland);
}

GlfwWindowContext::GlfwWindowContext(int width, int height, const std::string& title) {
  if (!displayAvailable()) {
    throw GlContextError("no display: neither $DISPLAY nor $WAYLAND_DISPLAY is set");
  }
  glfwSetErrorCallback(onGlfwError);
  if (!glfwInit()) throw GlContextError("GLFW could not start: " + lastGlfwError());
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_FALSE);  // keeps line widths > 1
  window_ = glfwCreateWindow(width, height, title.c_str(), nullptr, nullptr);
  if (!window_) {
    const std::string why = lastGlfwError();
    glfwTerminate();
    throw GlContextError("could not open an OpenGL 3.3 core window: " + why);
  }
  glfwMakeContextCurrent(window_);
  glfwSwapInterval(1);
  const std::string missing = loadGlFunctions(&glfwProc);
  if (!missing.empty()) {
    glfwDestroyWindow(window_);
    glfwTerminate();
    throw GlContextError("the OpenGL driver lacks: " + missing);
  }
}

GlfwWindowContext::~GlfwWindowContext() {
  if (window_) glfwDestroyWindow(window_);
  glfwTerminate();
}

void GlfwWindowContext::makeCurrent() { glfwMakeContextCurrent(window_); }

int GlfwWindowContext::width() const {
  int w = 0, h = 0;
  glfwGetFramebufferSize(window_, &w, &h);
  return w;
}

int GlfwWindowContext::height() const {
  int w = 0, h = 0;
  glfwGetFramebufferSize(window_, &w, &h);
  return h;
}

std::string GlfwWindowContext::description() const { return "GLFW window, " + currentGlDescription(); }

}  // namespace mapstation::gui
