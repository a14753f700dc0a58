#pragma once
// Where the renderer draws: a GLFW window or an OSMesa offscreen buffer, behind one small
// interface (an EGL surfaceless context could be a third). Creating a context makes it current
// and loads the GL 3.3 core functions through it.
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

struct GLFWwindow;

namespace mapstation::gui {

// No context could be made (no display, no OSMesa, GL too old); the message says which and why.
class GlContextError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class GlContext {
 public:
  virtual ~GlContext() = default;
  virtual void makeCurrent() = 0;
  // Size of the default framebuffer in pixels.
  virtual int width() const = 0;
  virtual int height() const = 0;
  virtual std::string description() const = 0;  // e.g. "OSMesa 1600x900, llvmpipe, 4.5 core"
};

// Offscreen, no display needed: OSMesa (libOSMesa.so.8, loaded at run time so the GUI never
// pulls it in). Throws GlContextError when OSMesa is missing or has no 3.3 core profile.
std::unique_ptr<GlContext> makeOsMesaContext(int width, int height);

// Reads the OSMesa colour buffer (RGBA8, bottom row first as GL stores it).
std::vector<std::uint8_t> readOsMesaBuffer(GlContext& context);

// A GLFW window with a 3.3 core context. Throws GlContextError when there is no display (the
// message says so, naming $DISPLAY / $WAYLAND_DISPLAY) or window creation fails.
class GlfwWindowContext : public GlContext {
 public:
  GlfwWindowContext(int width, int height, const std::string& title);
  ~GlfwWindowContext() override;
  void makeCurrent() override;
  int width() const override;
  int height() const override;
  std::string description() const override;
  GLFWwindow* window() const { return window_; }

 private:
  GLFWwindow* window_ = nullptr;
};

// True when a display server looks reachable ($DISPLAY or $WAYLAND_DISPLAY set), so callers can
// say "no display" before trying.
bool displayAvailable();

// The GL_RENDERER and GL_VERSION strings of the current context.
std::string currentGlDescription();

}  // namespace mapstation::gui
