#pragma once
// The GUI driven as an operator would, without a window: a headless GuiApp rendering into an
// OSMesa buffer, and ImGui 1.86 synthetic input (io.MousePos, io.MouseDown[], io.KeysDown[],
// io.MouseWheel) aimed at the hit boxes the panels record. One driver for the GUI interaction,
// step view, map editor and BALM workflow tests.
#include <imgui.h>

#include <Eigen/Core>
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "mapstation/gui/gl_context.hpp"
#include "mapstation/gui/gui_app.hpp"

namespace mapstation::test {

// The pipeline as the GUI runs it: steps do not save the session (the operator saves, Ctrl+S).
pipeline::Pipeline guiTestPipeline(pipeline::StepRegistry registry = pipeline::StepRegistry::standard());

// A job for the tests to watch, cancel and refuse: "odometry" that reports `units` times,
// sleeping `unit_ms` each, then moves every odometry pose `dz` metres up (one patch).
struct SlowOdometry {
  int units = 40;
  int unit_ms = 15;
  double dz = 1.0;
};
// `registry` with its "odometry" replaced by that step.
pipeline::StepRegistry withSlowOdometry(pipeline::StepRegistry registry, SlowOdometry slow = {});

// Where click() looks for its widget.
enum class ClickScroll {
  AsDrawn,    // where the last frame drew it, scrolled into view or not
  IntoPanel,  // first scrolls the main panel until the widget lies inside it (scrollTo), as an
              // operator would with the wheel; nothing when it is there already
};

// What the frames of a wait cost: how many were drawn and the slowest (wall clock of frame()).
struct FramesDrawn {
  int frames = 0;
  double max_frame_ms = 0.0;
};

struct GuiTestDriver {
  static constexpr int kWidth = 1280, kHeight = 900;
  static constexpr float kLogHeight = 150.f;  // the log strip along the bottom of the window

  explicit GuiTestDriver(pipeline::Pipeline pipeline = guiTestPipeline(), ClickScroll scroll = ClickScroll::AsDrawn);

  // One frame; returns how long frame() took (ms).
  double frame();
  void frames(int n);

  // The widget's hit box (x0, y0, x1, y1) recorded in the last frame; a missing one is a test
  // failure and gives -1s.
  bool has(const std::string& widget) const;
  std::array<float, 4> box(const std::string& widget) const;
  ImVec2 centre(const std::string& widget) const;

  // A click takes three frames: move there, press, release.
  void clickAt(ImVec2 pixel);
  // Clicks the widget's centre (scrolled to first with ClickScroll::IntoPanel). False, and a test
  // failure, when the widget is not drawn.
  bool click(const std::string& widget);
  // Scrolls the main panel (mouse wheel over it) until the widget lies between the title bar and
  // the log.
  void scrollTo(const std::string& widget);
  // Opens a step's section of the main panel (clicks "header/<step>"; the Odometry header records
  // no hit box, so its open flag is set in ImGui's window state, as a click on it would). False,
  // and a test failure, when "<step>/run" is not shown then.
  bool openSection(const std::string& step);
  // Press and release (two frames) with Ctrl and Shift as given.
  void key(int code, bool ctrl = false, bool shift = false);
  // A quick tap: pressed and released between two frames (the key is never down at frame time),
  // then one frame.
  void tap(int code, bool ctrl = false);
  // F12 with MAPSTATION_CAPTURE=file: the window saved as a PNG.
  void captureWindow(const std::string& file);

  // Draws frames until the display clouds are loaded (or the timeout), then one more.
  FramesDrawn waitForClouds(double timeout_s = 20.0);
  // Draws frames while a step runs (or until the timeout), then three for the UI thread to take
  // its result and push its command.
  void waitForJob(double timeout_s = 60.0);

  // The window pixel a map point is drawn at (on the grid editor's plane).
  ImVec2 pixelOf(double x, double y) const;
  // Press at the first map point, drag through the others, release: one stroke. Returns the frames
  // drawn; `max_frame_ms` (when given) is raised to the slowest.
  int stroke(const std::vector<Eigen::Vector2d>& path, double* max_frame_ms = nullptr);

  std::unique_ptr<gui::GlContext> context = gui::makeOsMesaContext(kWidth, kHeight);
  std::unique_ptr<gui::GuiApp> app;
  ClickScroll click_scroll;
};

// Clicks a text field, selects all (Ctrl+A), types `text` a character a frame; Enter when asked.
void typeInto(GuiTestDriver& d, const std::string& widget, const std::string& text, bool enter = false);

}  // namespace mapstation::test
