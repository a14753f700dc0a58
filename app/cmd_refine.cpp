// `mapstation refine SESSION`: the pipeline's refine step on its own (multiview NDT of all scan
// poses), saved into the session atomically like any --batch step. Only flag parsing lives here;
// the work is core/refine through core/pipeline's step "refine".
#include <iostream>
#include <string>
#include <vector>

#include "command.hpp"
#include "flags.hpp"
#include "mapstation/pipeline/console_runner.hpp"
#include "mapstation/pipeline/step_registry.hpp"
#include "mapstation/session/session.hpp"

namespace mapstation::app {
namespace {

const char* const kSynopsis =
    "usage: mapstation refine SESSION [--max-iterations N] [--bucket-size M] [--threads N] [--OPTION VALUE ...]\n"
    "                         [--json FILE]\n"
    "\n"
    "Refines every scan pose of SESSION jointly with multiview NDT and writes them as its refined\n"
    "poses (the optimized, odometry and initial poses stay). Starts from the optimized poses, else\n"
    "the odometry, else the initial ones. The session's \"refine\" settings are the base the flags\n"
    "override; every option of the step is a flag:\n";
const char* const kFooter =
    "Prints the map sharpness before and after (mean map entropy, plane thickness) and the pose change.\n"
    "Exit codes: 0 done, 1 an unreadable session or a failed refinement, 2 bad usage.";

const Command& refineCommand();

struct Arguments {
  std::string session, json;
  nlohmann::json options = nlohmann::json::object();
};

// The flags, writing into `out` (declared once for parsing and the usage text).
Flags refineFlags(Arguments& out) {
  Flags f;
  f.positional("SESSION", &out.session);
  // Every option of the step's table, plus the short names of the first build.
  for (const auto& spec : pipeline::StepRegistry::standard().optionSpecs("refine")) {
    Flags::Flag& flag = f.option(spec, &out.options);
    if (spec.name == "max_iterations") flag.alias("--iterations");
    if (spec.name == "bucket_size") flag.alias("--bucket");
  }
  f.path("--json", "FILE", "also write the step report (figures, timings) as JSON", &out.json);
  return f;
}

std::string refineUsage() {
  Arguments unused;
  return kSynopsis + refineFlags(unused).help() + "\n" + kFooter;
}

std::string parseArguments(const std::vector<std::string>& args, Arguments& out) {
  if (std::string problem = refineFlags(out).parse(args); !problem.empty()) return problem;
  if (out.session.empty()) return "missing SESSION (a session folder or its session.json)";
  return {};
}

int runRefine(const std::vector<std::string>& args) {
  Arguments a;
  if (const std::string problem = parseArguments(args, a); !problem.empty()) return usageError(refineCommand(), problem);
  pipeline::ConsoleRun run;
  run.program = "mapstation refine";
  run.session = a.session;
  run.steps = {"refine"};
  run.config = {{"refine", a.options}};
  if (!a.json.empty()) run.json_report = a.json;
  const pipeline::ConsoleRunResult result = pipeline::runOnConsole(run, std::cout, std::cerr);
  if (result.exit_code == 0) {
    std::cout << "saved the refined poses into " << (result.session.folder / session::kSessionFileName).string() << "\n";
  }
  return result.exit_code;
}

const Command& refineCommand() {
  static const Command command{"refine", "refine all scan poses of a session jointly (multiview NDT)",
                               refineUsage(), runRefine};
  return command;
}

const bool registered = registerCommand(refineCommand());

}  // namespace
}  // namespace mapstation::app
