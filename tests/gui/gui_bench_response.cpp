// gui_bench's responsiveness rows (issue #18's "Measured"): the time from an input to the end of
// the first frame whose 3D-view pixels show its effect, and the CPU an idle GUI uses — the real
// GLFW window (under Xvfb when scripts/bench runs it with xvfb-run) sampled from /proc, and the
// headless loop run the way the window's loop runs (wait while GuiApp::wantsToWait()).
#include <imgui.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>  // key numbers (the headless platform maps keys like the GLFW backend)

#include "mapstation/gui/gui_app.hpp"
#include "mapstation/gui/pick_id.hpp"

using namespace mapstation::gui;
using Clock = std::chrono::steady_clock;

namespace {

double msBetween(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::milli>(b - a).count(); }

// Pixels that differ between two RGBA images of the same size.
std::size_t changedPixels(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b) {
  if (a.size() != b.size()) return std::max(a.size(), b.size()) / 4;
  std::size_t n = 0;
  for (std::size_t i = 0; i + 3 < a.size(); i += 4) n += a[i] != b[i] || a[i + 1] != b[i + 1] || a[i + 2] != b[i + 2];
  return n;
}

// Frames until the picture settles (render on demand keeps it), at most 40.
void settle(GuiApp& app) {
  for (int i = 0; i < 40 && !(i >= 4 && app.wantsToWait()); ++i) app.frame();
}

struct Latency {
  std::vector<double> ms;
  int frames_max = 0, missed = 0;
};

// One trial: `input` just before a frame, as an event wakes the window's loop; then frames, each
// waited for (a one-pixel read), until the 3D view's pixels differ from before.
void trial(GuiApp& app, Latency& out, const std::function<void()>& input) {
  const std::vector<std::uint8_t> before = app.renderer().readColor();
  const auto t0 = Clock::now();
  input();
  for (int f = 1; f <= 30; ++f) {
    app.frame();
    (void)app.renderer().pick(0, 0);  // the frame's GPU work finished
    const auto t = Clock::now();
    if (changedPixels(before, app.renderer().readColor()) > 100) {
      out.ms.push_back(msBetween(t0, t));
      out.frames_max = std::max(out.frames_max, f);
      return;
    }
  }
  ++out.missed;
}

void printLatency(const char* event, const Latency& l, const char* note) {
  std::vector<double> ms = l.ms;
  std::sort(ms.begin(), ms.end());
  const double median = ms.empty() ? 0.0 : ms[ms.size() / 2], worst = ms.empty() ? 0.0 : ms.back();
  std::printf("%-44s %6zu %8d %11.1f %10.1f  %s%s\n", event, ms.size(), l.frames_max, median, worst, note,
              l.missed ? " (some inputs changed nothing)" : "");
}

}  // namespace

// The time from an input to the frame that shows it, on the GUI as it starts (render on demand,
// adaptive budget, 150k points), from the camera `start`.
void benchClickToVisible(GuiApp& app, const OrbitCamera& start) {
  app.state().render_on_demand = true;
  app.state().adaptive_budget = true;
  app.state().point_budget = 150000;
  app.state().view = View::Map;
  app.state().coloring = PointColoring::Height;
  app.camera() = start;
  settle(app);
  const int trials = 5;
  ImGuiIO& io = ImGui::GetIO();
  auto key = [&app](int code) {
    app.onKey(code, GLFW_PRESS, 0);
    app.onKey(code, GLFW_RELEASE, 0);
  };
  std::printf("\n%-44s %6s %8s %11s %10s  %s\n", "input to visible change (gui, 287k pts)", "trials", "frames", "median_ms",
              "worst_ms", "how");
  Latency view, back, top, colour, pick;
  for (int i = 0; i < trials; ++i) {
    trial(app, view, [&] { key(GLFW_KEY_3); });
    settle(app);
    trial(app, back, [&] { key(GLFW_KEY_1); });
    settle(app);
  }
  printLatency("key 3: map view -> loops view", view, "key event, the view switched and framed");
  printLatency("key 1: loops view -> map view", back, "key event");
  for (int i = 0; i < trials; ++i) {
    trial(app, top, [&] { key(GLFW_KEY_T); });
    app.camera() = start;
    settle(app);
  }
  printLatency("key T: top view", top, "key event");
  for (int i = 0; i < trials; ++i) {
    trial(app, colour, [&] { app.state().coloring = PointColoring::Intensity; });
    app.state().coloring = PointColoring::Height;
    settle(app);
  }
  printLatency("colouring height -> intensity", colour, "set between frames as the colour combo's choice does");
  // A click on the map (press, then release a frame later): the scan under it is selected and
  // drawn in the selection colour.
  // Where a scan's point is drawn (not the grid under the points): the first such pixel right of the panel.
  ImVec2 at(840.f, 300.f);
  bool found = false;
  for (int y = 100; y < 500 && !found; y += 10) {
    for (int x = 520; x < 1200 && !found; x += 10) {
      if (app.renderer().pick(x, y).kind == PickKind::Scan) {
        at = ImVec2(static_cast<float>(x), static_cast<float>(y));
        found = true;
      }
    }
  }
  for (int i = 0; i < trials; ++i) {
    trial(app, pick, [&] {
      io.MousePos = at;
      io.MouseDown[0] = true;
      app.frame();
      io.MouseDown[0] = false;
    });
    key(GLFW_KEY_ESCAPE);  // selection cleared
    settle(app);
  }
  printLatency("click on the map: scan selected", pick, "mouse press (one frame), then release; frames after the press");
}

// Orbiting the GUI (5 px a frame) at the default budget (150k, adaptive while moving, as the GUI
// starts) and at the full budget (every point: the slider's 20 M, adaptive off), with nothing else
// running and while a job (odometry) runs on the worker thread beside it.
void benchOrbitBudgets(GuiApp& app, const OrbitCamera& start) {
  std::printf("\n%-44s %-26s %9s %9s %9s %9s %16s\n", "orbit (gui, 287k pts)", "budget", "frame_ms", "p90_ms", "worst_ms", "fps",
              "drawn");
  const int frames = 20;
  for (const bool job : {false, true}) {
    for (const bool full : {false, true}) {
      app.state().render_on_demand = true;
      app.state().adaptive_budget = !full;
      app.state().point_budget = full ? 20000000 : 150000;
      app.camera() = start;
      settle(app);
      for (int i = 0; i < 6; ++i) {  // the adaptive budget settles over the first moving frames
        app.camera().orbit(-5.f, 0.f);
        app.frame();
      }
      if (job && !app.jobs().start("odometry", app.session()).empty()) {
        std::printf("%-44s (no job could start)\n", "");
        continue;
      }
      std::vector<double> times;
      std::size_t drawn_min = ~std::size_t{0}, drawn_max = 0;
      for (int f = 0; f < frames; ++f) {
        const auto t = Clock::now();
        app.camera().orbit(5.f, 0.f);
        app.frame();
        (void)app.renderer().pick(0, 0);
        times.push_back(msBetween(t, Clock::now()));
        drawn_min = std::min(drawn_min, app.lastFrame().points_drawn);
        drawn_max = std::max(drawn_max, app.lastFrame().points_drawn);
      }
      const bool still = !job || app.jobs().running();
      app.jobs().cancel();
      app.jobs().wait();
      for (int i = 0; i < 3; ++i) app.frame();
      double sum = 0;
      for (double t : times) sum += t;
      std::sort(times.begin(), times.end());
      const double mean = sum / frames;
      char label[64], drawn[48];
      std::snprintf(label, sizeof label, "%s%s", full ? "full: every point (20M), fixed" : "default: 150k, adaptive 35 ms",
                    job ? ", job runs" : "");
      std::snprintf(drawn, sizeof drawn, "%zu-%zu", drawn_min, drawn_max);
      std::printf("%-44s %-26s %9.1f %9.1f %9.1f %9.1f %16s%s\n", job ? "while odometry runs" : "nothing else running", label, mean,
                  times[static_cast<std::size_t>(0.9 * (frames - 1))], times.back(), 1000.0 / mean, drawn,
                  still ? "" : "  (the job ended within the row)");
    }
  }
  app.state().point_budget = 150000;
  app.state().adaptive_budget = true;
}

namespace {

// utime + stime of a process, in clock ticks (/proc/PID/stat fields 14 and 15).
long cpuTicks(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto close = text.rfind(')');
  if (close == std::string::npos) return -1;
  std::istringstream rest(text.substr(close + 2));
  std::string field;
  long utime = 0, stime = 0;
  for (int k = 3; k <= 15 && rest >> field; ++k) {
    if (k == 14) utime = std::atol(field.c_str());
    if (k == 15) stime = std::atol(field.c_str());
  }
  return utime + stime;
}

double processCpuSeconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) + 1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

}  // namespace

// The real window, idle: a child process runs runGuiWindow on `session` (no input arrives); after
// `settle_s` (loading done) its CPU time is sampled over `sample_s`. Call before anything starts a
// thread (the child is forked); returns the table's header and row, printed later by the caller.
std::string benchIdleWindow(const std::filesystem::path& session, double settle_s, double sample_s) {
  char line[512];
  std::string out;
  std::snprintf(line, sizeof line, "\n%-44s %12s %10s  %s\n", "idle GUI, nothing changes, no job", "cpu_%_core", "sampled_s", "how");
  out += line;
  const char* display = std::getenv("DISPLAY");
  if (!display || !*display) {
    std::snprintf(line, sizeof line, "%-44s %12s %10s  %s\n", "GLFW window", "-", "-",
                  "not measured: no DISPLAY (scripts/bench runs gui_bench under xvfb-run)");
    return out + line;
  }
  std::fflush(stdout);
  const pid_t child = fork();
  if (child == 0) {
    // The window's own output would mix into the table.
    if (!std::freopen("/dev/null", "w", stdout)) _exit(2);
    _exit(runGuiWindow(session));
  }
  std::this_thread::sleep_for(std::chrono::duration<double>(settle_s));
  int status = 0;
  if (child < 0 || waitpid(child, &status, WNOHANG) == child) {
    std::snprintf(line, sizeof line, "%-44s %12s %10s  %s\n", "GLFW window", "-", "-", "not measured: the window did not open");
    return out + line;
  }
  const long ticks0 = cpuTicks(child);
  const auto t0 = Clock::now();
  std::this_thread::sleep_for(std::chrono::duration<double>(sample_s));
  const long ticks1 = cpuTicks(child);
  const double wall = msBetween(t0, Clock::now()) / 1000.0;
  kill(child, SIGKILL);
  waitpid(child, &status, 0);
  const double cpu = static_cast<double>(ticks1 - ticks0) / static_cast<double>(sysconf(_SC_CLK_TCK));
  std::snprintf(line, sizeof line, "%-44s %12.1f %10.1f  %s\n", "GLFW window (Xvfb), 12-scan session", 100.0 * cpu / wall, wall,
                "the child process's utime+stime (/proc), from 12 s after it opened");
  return out + line;
}

// The headless GuiApp run as the window's loop runs it (a frame, or a 1 s wait while wantsToWait()
// says nothing changes), its process CPU time over `sample_s`.
void benchIdleHeadless(GuiApp& app, double sample_s) {
  app.state().render_on_demand = true;
  settle(app);
  const double cpu0 = processCpuSeconds();
  const auto t0 = Clock::now();
  int frames = 0, waits = 0;
  while (msBetween(t0, Clock::now()) < 1000.0 * sample_s) {
    if (app.wantsToWait()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(100));  // glfwWaitEventsTimeout(1 s) returns at once on an event
      ++waits;
      if (waits % 10 == 0) {
        app.frame();  // the loop's frame after each 1 s timeout
        ++frames;
      }
    } else {
      app.frame();
      ++frames;
    }
  }
  const double wall = msBetween(t0, Clock::now()) / 1000.0;
  const double cpu = processCpuSeconds() - cpu0;
  char how[160];
  std::snprintf(how, sizeof how, "this process's CPU time; %d frames drawn in %.1f s (wantsToWait between them)", frames, wall);
  std::printf("\n%-44s %12s %10s  %s\n", "idle GUI (headless), nothing changes, no job", "cpu_%_core", "sampled_s", "how");
  std::printf("%-44s %12.1f %10.1f  %s\n", "headless loop (OSMesa), wantsToWait", 100.0 * cpu / wall, wall, how);
}
