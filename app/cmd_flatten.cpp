// `mapstation flatten`: a session's scans (best poses) -> a ROS map_server grid map, without
// changing the session. Only flag parsing lives here; the work is the pipeline step "flatten"
// (core/pipeline/src/steps/flatten_step.cpp over core/mapping).
#include <iostream>
#include <string>
#include <vector>

#include "command.hpp"
#include "flags.hpp"
#include "mapstation/pipeline/console_progress.hpp"
#include "mapstation/pipeline/step_registry.hpp"
#include "mapstation/io/grid_map_io.hpp"
#include "mapstation/mapping/grid_diff.hpp"
#include "mapstation/session/session.hpp"

namespace mapstation::app {
namespace {

const char* const kSynopsis =
    "usage: mapstation flatten SESSION -o MAP.yaml [--resolution 0.05] [--band 0.1,1.8] [--poses best]\n"
    "\n"
    "Flattens the session's scans, each placed by its best pose (or --poses initial|odometry|\n"
    "optimized|refined), into a 2D occupancy grid written as MAP.yaml + MAP.pgm (ROS map_server).\n";
const char* const kFooter =
    "The session's own settings.flatten are the base the flags override; the session itself is\n"
    "not changed (`mapstation --batch SESSION --steps flatten` stores the grid in it).\n"
    "Exit codes: 0 done, 1 bad input or no floor found, 2 bad usage.";

// The flags: the session, the output and the step options they set (declared once for parsing
// and the usage text).
Flags flattenFlags(std::string& session_path, std::string& output, nlohmann::json& flags) {
  Flags f;
  f.positional("SESSION", &session_path);
  f.path("-o", "MAP.yaml", "the grid map's YAML (the image is written beside it)", &output)
      .alias("--output")
      .allowEmpty();
  f.number("--resolution", "M", "cell size in metres, default 0.05", [&flags](double m) { flags["resolution"] = m; });
  f.custom("--band", FlagKind::String, "LO,HI", "heights above the floor that block the robot, default 0.1,1.8 m",
           [&flags](const std::string& v) -> std::string {
             const std::size_t comma = v.find(',');
             const auto lo = comma != std::string::npos ? parseNumber(v.substr(0, comma)) : std::nullopt;
             const auto hi = comma != std::string::npos ? parseNumber(v.substr(comma + 1)) : std::nullopt;
             if (!lo || !hi) return "--band needs two numbers LO,HI, got '" + v + "'";
             flags["min_height"] = *lo;
             flags["max_height"] = *hi;
             return {};
           });
  f.custom("--poses", FlagKind::String, "SET", "best (default), initial, odometry, optimized or refined",
           [&flags](const std::string& v) {
             flags["poses"] = v;
             return std::string();
           })
      .allowEmpty();
  return f;
}

std::string flattenUsage() {
  std::string session, output;
  nlohmann::json flags;
  return kSynopsis + flattenFlags(session, output, flags).help() + "\n" + kFooter;
}

const Command& flattenCommand();

int runFlatten(const std::vector<std::string>& args) {
  std::string session_path, output;
  nlohmann::json flags = nlohmann::json::object();
  if (const std::string problem = flattenFlags(session_path, output, flags).parse(args); !problem.empty()) {
    return usageError(flattenCommand(), problem);
  }
  if (session_path.empty()) return usageError(flattenCommand(), "SESSION is required");
  if (output.empty()) return usageError(flattenCommand(), "-o MAP.yaml is required");
  if (std::filesystem::is_regular_file(session_path) &&
      std::filesystem::path(session_path).filename() != session::kSessionFileName) {
    std::cerr << "mapstation flatten: error: " << session_path
              << ": a single point cloud is not supported yet: the floor is found below the scan origins, "
                 "so flatten needs a session (make one with `mapstation new`)\n";
    return 1;
  }
  session::Session s = session::loadSession(session_path);
  nlohmann::json options = s.settings.contains("flatten") && s.settings["flatten"].is_object()
                               ? s.settings["flatten"]
                               : nlohmann::json::object();
  for (const auto& [key, value] : flags.items()) options[key] = value;
  options["output"] = std::filesystem::absolute(output).string();
  auto step = pipeline::StepRegistry::standard().create("flatten", options);
  pipeline::ConsoleProgress progress(std::cerr);
  const pipeline::StepResult result = step->run(s, progress);
  result.command->apply(s);  // the step returns the grid; this command writes only the map
  io::writeGridMap(output, s.grid_data->grid);
  std::cout << "flatten: " << result.summary.text << "\nwrote " << output << "\n";
  return 0;
}

const Command& flattenCommand() {
  static const Command command{"flatten", "flatten a session's scans into a 2D grid map (PGM + YAML)", flattenUsage(),
                               runFlatten};
  return command;
}

const bool registered = registerCommand(flattenCommand());

}  // namespace
}  // namespace mapstation::app
