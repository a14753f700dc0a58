// `mapstation refine SESSION`: the pipeline's refine step on its own (multiview NDT of all scan
// poses), saved into the session atomically like any --batch step. Only flag parsing lives here;
// the work is core/refine through core/pipeline's step "refine".
#include <atomic>
#include <csignal>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "command.hpp"
#include "flags.hpp"
#include "mapstation/io/atomic_file.hpp"
#include "mapstation/pipeline/console_progress.hpp"
#include "mapstation/pipeline/pipeline.hpp"
#include "mapstation/pipeline/pipeline_report.hpp"
#include "mapstation/session/command.hpp"
#include "mapstation/session/session.hpp"

namespace mapstation::app {
namespace {

const char* const kSynopsis =
    "usage: mapstation refine SESSION [--iterations N] [--bucket M] [--threads N] [--json FILE]\n"
    "\n"
    "Refines every scan pose of SESSION jointly with multiview NDT and writes them as its refined\n"
    "poses (the optimized, odometry and initial poses stay). Starts from the optimized poses, else\n"
    "the odometry, else the initial ones. Other settings come from the session's \"refine\" settings.\n";
const char* const kFooter =
    "Prints the map sharpness before and after (mean map entropy, plane thickness) and the pose change.\n"
    "Exit codes: 0 done, 1 an unreadable session or a failed refinement, 2 bad usage.";

const Command& refineCommand();

std::atomic<bool> g_interrupted{false};
extern "C" void onRefineInterrupt(int) { g_interrupted.store(true); }

struct Arguments {
  std::string session, json;
  nlohmann::json options = nlohmann::json::object();
};

// The flags, writing into `out` (declared once for parsing and the usage text).
Flags refineFlags(Arguments& out) {
  Flags f;
  f.positional("SESSION", &out.session);
  f.integer<int>("--iterations", "N", "outer iterations (bucket rebuilds), default 30",
                 [&out](int n) { out.options["max_iterations"] = n; }, FlagBounds::atLeast(1.0));
  f.number("--bucket", "M", "bucket edge in metres, default 0.3", [&out](double m) { out.options["bucket_size"] = m; },
           FlagBounds::positive(), "a positive number of metres");
  f.integer<int>("--threads", "N", "0 = all cores (default)", [&out](int n) { out.options["threads"] = n; },
                 FlagBounds::atLeast(0.0));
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
  if (!a.json.empty()) {
    const std::filesystem::path folder = std::filesystem::path(a.json).parent_path();
    if (!folder.empty() && !std::filesystem::is_directory(folder)) {
      std::cerr << "mapstation refine: error: the folder of --json does not exist: " << folder.string() << "\n";
      return 1;
    }
  }
  session::Session session = session::loadSession(a.session);  // IoError names the file
  pipeline::PipelineOptions options;
  options.config = {{"refine", a.options}};
  const pipeline::Pipeline pipeline(pipeline::StepRegistry::standard(), options);
  session::CommandStack stack;
  g_interrupted.store(false);
  const auto previous = std::signal(SIGINT, onRefineInterrupt);
  pipeline::ConsoleProgress progress(std::cerr, pipeline::ConsoleProgressOptions::forStderr(), &g_interrupted);
  const pipeline::PipelineResult result = pipeline.run(session, stack, {"refine"}, progress);
  std::signal(SIGINT, previous == SIG_ERR ? SIG_DFL : previous);
  std::cout << pipeline::summaryTable(result) << std::flush;
  if (!a.json.empty()) {
    nlohmann::json report = pipeline::reportJson(result);
    report["session"] = session.folder.string();
    io::writeFileAtomically(a.json, report.dump(2) + "\n");
  }
  if (const pipeline::StepOutcome* problem = result.firstProblem()) {
    std::cerr << "mapstation refine: error: " << session.folder.string() << ": " << problem->message << "\n";
    return 1;
  }
  std::cout << "saved the refined poses into " << (session.folder / session::kSessionFileName).string() << "\n";
  return 0;
}

const Command& refineCommand() {
  static const Command command{"refine", "refine all scan poses of a session jointly (multiview NDT)",
                               refineUsage(), runRefine};
  return command;
}

const bool registered = registerCommand(refineCommand());

}  // namespace
}  // namespace mapstation::app
