// `mapstation --screenshot OUT.png SESSION [--view ...] [--size WxH]`: the session rendered
// offscreen (OSMesa) by the GUI's renderer. Only flag parsing here; the work is gui/screenshot.
#include <iostream>
#include <string>
#include <vector>

#include "command.hpp"
#include "mapstation/session/session.hpp"
#ifdef MAPSTATION_HAVE_GUI
#include "mapstation/gui/gl_context.hpp"
#include "mapstation/gui/screenshot.hpp"
#include "mapstation/pipeline/console_progress.hpp"
#endif

namespace mapstation::app {
namespace {

const char* const kUsage =
    "usage: mapstation --screenshot OUT.png SESSION [--view map|graph|loops|grid|plan] [--size 1600x900]\n"
    "                               [--color height|intensity|scan|correction] [--voxel M] [--point-size PX]\n"
    "\n"
    "Renders SESSION (a session folder or its session.json) with the GUI's renderer into an offscreen\n"
    "OSMesa buffer (no display needed) and writes OUT.png.\n"
    "  --view        map (points by height + trajectory, default), graph (pose-graph edges by kind),\n"
    "                loops (loop closures by status), grid (the occupancy grid), plan (grid + path)\n"
    "  --size        image size in pixels, default 1600x900\n"
    "  --color       point colouring in the map view, default height\n"
    "  --voxel       display voxel in metres; default 0 draws every point at full resolution\n"
    "  --point-size  pixels per point, default 1\n"
    "Exit codes: 0 written, 1 unreadable session, a view with nothing to show, or no OSMesa; 2 bad usage.";

const Command& screenshotCommand();

int runScreenshot(const std::vector<std::string>& args) {
#ifndef MAPSTATION_HAVE_GUI
  std::cerr << "mapstation --screenshot: this build has no GUI renderer (GLFW/ImGui/OSMesa were missing at build time)\n";
  return 1;
#else
  std::vector<std::string> positional;
  gui::ScreenshotOptions options;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    const bool takes_value = a == "--view" || a == "--size" || a == "--color" || a == "--voxel" || a == "--point-size";
    if (!takes_value) {
      if (a.rfind("--", 0) == 0) return usageError(screenshotCommand(), "unknown option '" + a + "'");
      positional.push_back(a);
      continue;
    }
    if (i + 1 >= args.size()) return usageError(screenshotCommand(), a + " needs a value");
    const std::string v = args[++i];
    if (a == "--view") {
      const auto view = gui::viewFromName(v);
      if (!view) return usageError(screenshotCommand(), "unknown view '" + v + "' (map, graph, loops, grid, plan)");
      options.view = *view;
    } else if (a == "--size") {
      const auto x = v.find('x');
      const auto w = x == std::string::npos ? std::nullopt : parseInteger<int>(v.substr(0, x));
      const auto h = x == std::string::npos ? std::nullopt : parseInteger<int>(v.substr(x + 1));
      if (!w || !h) return usageError(screenshotCommand(), "--size wants WIDTHxHEIGHT, e.g. 1600x900, not '" + v + "'");
      options.width = *w;
      options.height = *h;
    } else if (a == "--color") {
      bool found = false;
      for (auto c : {gui::PointColoring::Height, gui::PointColoring::Intensity, gui::PointColoring::Scan,
                     gui::PointColoring::Correction}) {
        if (v == gui::pointColoringName(c)) options.coloring = c, found = true;
      }
      if (!found) return usageError(screenshotCommand(), "unknown colouring '" + v + "' (height, intensity, scan, correction)");
    } else if (a == "--voxel") {
      const auto m = parseNumber(v);
      if (!m) return usageError(screenshotCommand(), "--voxel wants metres, not '" + v + "'");
      options.voxel_size = *m;
    } else if (a == "--point-size") {
      const auto px = parseNumber(v);
      if (!px) return usageError(screenshotCommand(), "--point-size wants pixels, not '" + v + "'");
      options.point_size = static_cast<float>(*px);
    }
  }
  if (positional.size() != 2) return usageError(screenshotCommand(), "expected OUT.png and SESSION");
  const std::string problem = options.validate();
  if (!problem.empty()) return usageError(screenshotCommand(), problem);
  const session::Session session = session::loadSession(positional[1]);
  pipeline::Progress quiet;
  try {
    const gui::ScreenshotResult result = gui::writeSessionScreenshot(session, positional[0], options, quiet);
    for (const auto& w : result.warnings) std::cerr << "mapstation --screenshot: warning: " << w << "\n";
    std::cout << "wrote " << positional[0] << " (" << gui::viewName(options.view) << " view, " << options.width << "x"
              << options.height << "): " << result.summary() << "\n";
  } catch (const gui::EmptyViewError& e) {
    std::cerr << "mapstation --screenshot: " << positional[1] << ": " << e.what() << "\n";
    return 1;
  }
  return 0;
#endif
}

const Command& screenshotCommand() {
  static const Command command{"--screenshot", "render a session to a PNG without a display (OSMesa)", kUsage, runScreenshot};
  return command;
}

const bool registered = registerCommand(screenshotCommand());

}  // namespace
}  // namespace mapstation::app
