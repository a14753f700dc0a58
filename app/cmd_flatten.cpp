// `mapstation flatten`: a session's scans (best poses) -> a ROS map_server grid map, without
// changing the session. Only flag parsing lives here; the work is the pipeline step "flatten"
// (core/pipeline/src/steps/flatten_step.cpp over core/mapping).
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "command.hpp"
#include "flags.hpp"
#include "mapstation/pipeline/console_runner.hpp"
#include "mapstation/pipeline/step_registry.hpp"
#include "mapstation/io/grid_map_io.hpp"
#include "mapstation/mapping/grid_diff.hpp"
#include "mapstation/session/session.hpp"

namespace mapstation::app {
namespace {

const char* const kSynopsis =
    "usage: mapstation flatten SESSION -o MAP.yaml [--resolution M] [--band LO,HI] [--poses SET] [--OPTION VALUE ...]\n"
    "\n"
    "Flattens the session's scans, each placed by its best pose (or --poses initial|odometry|\n"
    "optimized|refined), into a 2D occupancy grid written as MAP.yaml + MAP.pgm (ROS map_server).\n"
    "Every option of the flatten step is a flag:\n";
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
  f.custom("--band", FlagKind::String, "LO,HI", "--min-height and --max-height at once",
           [&flags](const std::string& v) -> std::string {
             const std::size_t comma = v.find(',');
             const auto lo = comma != std::string::npos ? parseNumber(v.substr(0, comma)) : std::nullopt;
             const auto hi = comma != std::string::npos ? parseNumber(v.substr(comma + 1)) : std::nullopt;
             if (!lo || !hi) return "--band needs two numbers LO,HI, got '" + v + "'";
             flags["min_height"] = *lo;
             flags["max_height"] = *hi;
             return {};
           });
  for (const auto& spec : pipeline::StepRegistry::standard().optionSpecs("flatten")) {
    if (spec.name != "output") f.option(spec, &flags);  // -o above
  }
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
  // The flatten step through the shared console runner, the session's settings.flatten as the
  // base; the session on disk is not changed. The step returns the grid in its command; only the
  // map is written here (YAML + PGM, as `-o` asks).
  flags["output"] = std::filesystem::absolute(output).string();
  pipeline::ConsoleRun run;
  run.program = "mapstation flatten";
  run.session = session_path;
  run.steps = {"flatten"};
  run.config = {{"flatten", flags}};
  run.save = false;
  const pipeline::ConsoleRunResult result = pipeline::runOnConsole(run, std::cout, std::cerr);
  if (result.exit_code != 0) return result.exit_code;
  if (!result.session.grid_data) {
    std::cerr << "mapstation flatten: error: the flatten step returned no grid\n";
    return 1;
  }
  io::writeGridMap(output, result.session.grid_data->grid);
  std::cout << "wrote " << output << "\n";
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
