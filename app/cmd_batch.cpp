// `mapstation --batch`: runs processing steps on a session without the GUI, with a console
// progress line per step, a summary table at the end and an optional JSON report.
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "command.hpp"
#include "flags.hpp"
#include "mapstation/pipeline/console_runner.hpp"
#include "mapstation/pipeline/step_registry.hpp"

namespace mapstation::app {
namespace {

namespace fs = std::filesystem;
using pipeline::StepRegistry;

const Command& batchCommand();

struct BatchArgs {
  fs::path session;
  std::optional<std::string> steps;
  std::optional<fs::path> config;
  std::optional<fs::path> json_report;
  bool list_options = false;
};

// The flags, writing into `out` (declared once for parsing and the usage text).
Flags batchFlags(BatchArgs& out, std::string& session) {
  Flags f;
  f.positional("SESSION", &session);
  f.text("--steps", "LIST",
         "comma-separated steps to run, always in this order (default: all):\n" +
             pipeline::StepRegistry::standard().namesText(),
         &out.steps)
      .onlyOnce();
  f.path("--config", "FILE",
         "JSON object of options by step name, e.g. {\"odometry\": {...}};\n"
         "merged over the session's own settings for that step",
         &out.config)
      .onlyOnce();
  f.path("--json", "REPORT",
         "also write the outcome of every step (name, status, seconds, message,\n"
         "figures) as JSON",
         &out.json_report)
      .onlyOnce();
  f.toggle("--list-options", "print every step's options (name, description, unit, bounds, default) and exit",
           &out.list_options);
  return f;
}

std::string batchUsage() {
  BatchArgs unused;
  std::string session;
  return "usage: mapstation --batch SESSION [--steps LIST] [--config FILE] [--json REPORT]\n"
         "       mapstation --batch --list-options\n"
         "\n"
         "Runs the processing steps on SESSION (a session folder or its session.json), one after\n"
         "another, saving the session after each step. Stops at the first step that fails; the\n"
         "session then keeps the results of the steps before it. Ctrl-C cancels the running step.\n"
         "\n" +
         batchFlags(unused, session).help() +
         "\n\n"
         "exit status: 0 all steps succeeded, 1 a step failed or was cancelled, 2 bad usage";
}

// Returns the usage problem, empty when the arguments are fine.
std::string parseArgs(const std::vector<std::string>& args, BatchArgs& out) {
  std::string session;
  if (std::string problem = batchFlags(out, session).parse(args); !problem.empty()) return problem;
  if (out.list_options) return {};
  if (session.empty()) return "missing SESSION (a session folder or its session.json)";
  out.session = session;
  return {};
}

int runBatch(const std::vector<std::string>& args) {
  BatchArgs parsed;
  if (const std::string problem = parseArgs(args, parsed); !problem.empty()) {
    return usageError(batchCommand(), problem);
  }
  if (parsed.list_options) {
    const StepRegistry registry = StepRegistry::standard();
    for (const std::string& step : registry.names()) std::cout << step << ":\n" << registry.optionHelp(step);
    return 0;
  }
  pipeline::ConsoleRun run;
  run.program = "mapstation --batch";
  run.session = parsed.session;
  if (parsed.steps) {
    try {
      run.steps = StepRegistry::standard().parseStepList(*parsed.steps);
    } catch (const pipeline::UnknownStepError& e) {
      return usageError(batchCommand(), e.what());
    }
  }
  run.config_file = parsed.config;
  run.json_report = parsed.json_report;
  return pipeline::runOnConsole(run, std::cout, std::cerr).exit_code;
}

const Command& batchCommand() {
  static const Command command{"--batch", "run processing steps on a session without the GUI", batchUsage(),
                               runBatch};
  return command;
}

[[maybe_unused]] const bool registered = registerCommand(batchCommand());

}  // namespace
}  // namespace mapstation::app
