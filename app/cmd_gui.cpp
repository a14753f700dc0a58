// The GUI modes: `mapstation` (empty GUI), `mapstation SESSION_DIR`, `mapstation --demo`.
// Only the choice of what to open lives here; the GUI itself is gui/.
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "command.hpp"
#ifdef MAPSTATION_HAVE_GUI
#include "mapstation/gui/gl_context.hpp"
#include "mapstation/gui/gui_app.hpp"
#endif

namespace mapstation::app {

// Called by main.cpp for `mapstation` and `mapstation SESSION_DIR`.
int runGuiMode(const std::optional<std::string>& session_folder) {
#ifndef MAPSTATION_HAVE_GUI
  std::cerr << "mapstation: this build has no GUI (GLFW, Dear ImGui or OSMesa were missing at build time); "
               "use `mapstation --batch SESSION` or another command\n";
  return 1;
#else
  if (!gui::displayAvailable()) {
    std::cerr << "mapstation: no display ($DISPLAY and $WAYLAND_DISPLAY are not set), so the GUI cannot open.\n"
                 "  Without a display: `mapstation --batch SESSION` runs the pipeline, `mapstation --screenshot OUT.png SESSION`\n"
                 "  renders a view offscreen, `mapstation --help` lists every command.\n";
    return 1;
  }
  std::optional<std::filesystem::path> folder;
  if (session_folder) folder = *session_folder;
  return gui::runGuiWindow(folder);
#endif
}

namespace {

const char* const kUsage =
    "usage: mapstation --demo\n"
    "\n"
    "Opens the GUI on the built-in garage demo. It uses $MAPSTATION_DEMO_DIR, else demo-out/garage\n"
    "(what scripts/demo makes) when it holds a session, else simulates a 20 s garage drive once into\n"
    "${XDG_CACHE_HOME:-~/.cache}/mapstation/demo-garage and opens that (cached for the next time).";

const Command& demoCommand();

std::filesystem::path demoCacheFolder() {
  if (const char* dir = std::getenv("MAPSTATION_DEMO_DIR"); dir && *dir) return dir;
  if (std::filesystem::exists("demo-out/garage/session.json")) return "demo-out/garage";
  const char* xdg = std::getenv("XDG_CACHE_HOME");
  const char* home = std::getenv("HOME");
  const std::filesystem::path cache = xdg && *xdg ? std::filesystem::path(xdg) : std::filesystem::path(home ? home : "/tmp") / ".cache";
  return cache / "mapstation" / "demo-garage";
}

int runDemo(const std::vector<std::string>& args) {
  if (!args.empty()) return usageError(demoCommand(), "--demo takes no arguments");
#ifdef MAPSTATION_HAVE_GUI
  if (!gui::displayAvailable()) return runGuiMode(std::nullopt);  // says "no display" before simulating
#endif
  const std::filesystem::path folder = demoCacheFolder();
  if (!std::filesystem::exists(folder / "session.json")) {
    std::cout << "simulating the garage demo into " << folder << " (once; about 10 s)\n";
    for (const auto& c : commands()) {
      if (c.name != "simulate") continue;
      const int rc = c.run({"--out", folder.string(), "--scenario", "garage", "--duration", "20", "--seed", "1", "--force"});
      if (rc != 0) return rc;
    }
  }
  return runGuiMode(folder.string());
}

const Command& demoCommand() {
  static const Command command{"--demo", "open the GUI on the built-in garage demo", kUsage, runDemo};
  return command;
}

const bool registered = registerCommand(demoCommand());

}  // namespace
}  // namespace mapstation::app
