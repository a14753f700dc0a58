// `mapstation --screenshot OUT.png SESSION [--view ...] [--size WxH]`: the session rendered
// offscreen (OSMesa) by the GUI's renderer. Only flag parsing here; the work is gui/screenshot.
#include <iostream>
#include <string>
#include <vector>

#include "command.hpp"
#include "flags.hpp"
#include "mapstation/session/session.hpp"
#ifdef MAPSTATION_HAVE_GUI
#include "mapstation/gui/gl_context.hpp"
#include "mapstation/gui/screenshot.hpp"
#include "mapstation/pipeline/console_progress.hpp"
#endif

namespace mapstation::app {
namespace {

const char* const kSynopsis =
    "usage: mapstation --screenshot OUT.png SESSION [--view map|graph|loops|grid|plan] [--size 1600x900]\n"
    "                               [--color height|intensity|scan|correction] [--voxel M] [--point-size PX]\n"
    "\n"
    "Renders SESSION (a session folder or its session.json) with the GUI's renderer into an offscreen\n"
    "OSMesa buffer (no display needed) and writes OUT.png.\n";
const char* const kExitCodes =
    "Exit codes: 0 written, 1 unreadable session, a view with nothing to show, or no OSMesa; 2 bad usage.";

const Command& screenshotCommand();

#ifdef MAPSTATION_HAVE_GUI
// The flags, writing into `options` and `positional` (declared once for parsing and the usage text).
Flags screenshotFlags(gui::ScreenshotOptions& options, std::vector<std::string>& positional) {
  Flags f;
  f.positionals(&positional);
  f.choice("--view", "VIEW",
           "map (points by height + trajectory, default), graph (pose-graph edges by kind),\n"
           "loops (loop closures by status), grid (the occupancy grid), plan (grid + path)",
           "map, graph, loops, grid, plan", gui::viewFromName, &options.view, "view");
  f.custom("--size", FlagKind::String, "WxH", "image size in pixels, default 1600x900",
           [&options](const std::string& v) -> std::string {
             const auto x = v.find('x');
             const auto w = x == std::string::npos ? std::nullopt : parseInteger<int>(v.substr(0, x));
             const auto h = x == std::string::npos ? std::nullopt : parseInteger<int>(v.substr(x + 1));
             if (!w || !h) return "--size wants WIDTHxHEIGHT, e.g. 1600x900, not '" + v + "'";
             options.width = *w;
             options.height = *h;
             return {};
           });
  f.custom("--color", FlagKind::String, "NAME", "point colouring in the map view, default height",
           [&options](const std::string& v) -> std::string {
             for (auto c : {gui::PointColoring::Height, gui::PointColoring::Intensity, gui::PointColoring::Scan,
                            gui::PointColoring::Correction}) {
               if (v == gui::pointColoringName(c)) {
                 options.coloring = c;
                 return {};
               }
             }
             return "unknown colouring '" + v + "' (height, intensity, scan, correction)";
           });
  f.number("--voxel", "M", "display voxel in metres; default 0 draws every point at full resolution",
           [&options](double m) { options.voxel_size = m; }, {}, "metres");
  f.number("--point-size", "PX", "pixels per point, default 1",
           [&options](double px) { options.point_size = static_cast<float>(px); }, {}, "pixels");
  return f;
}
#endif

std::string screenshotUsage() {
#ifdef MAPSTATION_HAVE_GUI
  gui::ScreenshotOptions unused;
  std::vector<std::string> positional;
  return kSynopsis + screenshotFlags(unused, positional).help() + "\n" + kExitCodes;
#else
  return std::string(kSynopsis) + kExitCodes;
#endif
}

int runScreenshot(const std::vector<std::string>& args) {
#ifndef MAPSTATION_HAVE_GUI
  (void)args;
  std::cerr << "mapstation --screenshot: this build has no GUI renderer (GLFW/ImGui/OSMesa were missing at build time)\n";
  return 1;
#else
  std::vector<std::string> positional;
  gui::ScreenshotOptions options;
  if (const std::string problem = screenshotFlags(options, positional).parse(args); !problem.empty()) {
    return usageError(screenshotCommand(), problem);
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
  static const Command command{"--screenshot", "render a session to a PNG without a display (OSMesa)",
                               screenshotUsage(), runScreenshot};
  return command;
}

const bool registered = registerCommand(screenshotCommand());

}  // namespace
}  // namespace mapstation::app
