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
#include "mapstation/io/atomic_file.hpp"
#include "mapstation/pipeline/console_progress.hpp"
#include "mapstation/pipeline/pipeline.hpp"
#include "mapstation/pipeline/pipeline_report.hpp"
#include "mapstation/session/command.hpp"
#include "mapstation/session/session.hpp"

namespace mapstation::app {
namespace {

const char* const kUsage =
    "usage: mapstation refine SESSION [--iterations N] [--bucket M] [--threads N] [--json FILE]\n"
    "\n"
    "Refines every scan pose of SESSION jointly with multiview NDT and writes them as its refined\n"
    "poses (the optimized, odometry and initial poses stay). Starts from the optimized poses, else\n"
    "the odometry, else the initial ones. Other settings come from the session's \"refine\" settings.\n"
    "  --iterations N   outer iterations (bucket rebuilds), default 30\n"
    "  --bucket M       bucket edge in metres, default 0.3\n"
    "  --threads N      0 = all cores (default)\n"
    "  --json FILE      also write the step report (figures, timings) as JSON\n"
    "Prints the map sharpness before and after (mean map entropy, plane thickness) and the pose change.\n"
    "Exit codes: 0 done, 1 an unreadable session or a failed refinement, 2 bad usage.";

const Command& refineCommand();

std::atomic<bool> g_interrupted{false};
extern "C" void onRefineInterrupt(int) { g_interrupted.store(true); }

struct Arguments {
  std::string session, json;
  nlohmann::json options = nlohmann::json::object();
};

std::string parseArguments(const std::vector<std::string>& args, Arguments& out) {
  for (std::size_t i = 0; i < args.size(); ++i) {
    std::string flag = args[i];
    std::optional<std::string> value;
    if (const auto eq = flag.find('='); flag.rfind("--", 0) == 0 && eq != std::string::npos) {
      value = flag.substr(eq + 1);
      flag = flag.substr(0, eq);
    }
    if (flag.empty() || flag[0] != '-') {
      if (!out.session.empty()) return "more than one SESSION ('" + out.session + "', '" + flag + "')";
      out.session = flag;
      continue;
    }
    if (flag != "--iterations" && flag != "--bucket" && flag != "--threads" && flag != "--json") {
      return "unknown argument '" + args[i] + "'";
    }
    if (!value) {
      if (i + 1 >= args.size()) return flag + " needs a value";
      value = args[++i];
    }
    const std::string& v = *value;
    if (flag == "--json") {
      if (v.empty()) return "--json needs a file name";
      out.json = v;
    } else if (flag == "--bucket") {
      const auto number = parseNumber(v);
      if (!number || *number <= 0.0) return "--bucket needs a positive number of metres, got '" + v + "'";
      out.options["bucket_size"] = *number;
    } else {
      const auto n = parseInteger<int>(v);
      if (!n || *n < (flag == "--threads" ? 0 : 1)) {
        return flag + " needs an integer >= " + (flag == "--threads" ? "0" : "1") + ", got '" + v + "'";
      }
      out.options[flag == "--threads" ? "threads" : "max_iterations"] = *n;
    }
  }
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
  static const Command command{"refine", "refine all scan poses of a session jointly (multiview NDT)", kUsage, runRefine};
  return command;
}

const bool registered = registerCommand(refineCommand());

}  // namespace
}  // namespace mapstation::app
