// `mapstation --batch`: runs processing steps on a session without the GUI, with a console
// progress line per step, a summary table at the end and an optional JSON report.
#include <atomic>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <optional>
#include <string>
#include <vector>

#include "command.hpp"
#include "flags.hpp"
#include "mapstation/io/atomic_file.hpp"
#include "mapstation/io/error.hpp"
#include "mapstation/pipeline/console_progress.hpp"
#include "mapstation/pipeline/pipeline.hpp"
#include "mapstation/pipeline/pipeline_report.hpp"
#include "mapstation/session/command.hpp"
#include "mapstation/session/session.hpp"

namespace mapstation::app {
namespace {

namespace fs = std::filesystem;
using pipeline::StepRegistry;

const Command& batchCommand();

// Set by Ctrl-C; the running step sees it through Progress::cancelled() and stops cleanly, so
// the session stays as saved after the last finished step.
std::atomic<bool> g_interrupted{false};
extern "C" void onInterrupt(int) { g_interrupted.store(true); }

struct BatchArgs {
  fs::path session;
  std::optional<std::string> steps;
  std::optional<fs::path> config;
  std::optional<fs::path> json_report;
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
  return f;
}

std::string batchUsage() {
  BatchArgs unused;
  std::string session;
  return "usage: mapstation --batch SESSION [--steps LIST] [--config FILE] [--json REPORT]\n"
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
  if (session.empty()) return "missing SESSION (a session folder or its session.json)";
  out.session = session;
  return {};
}

nlohmann::json readConfig(const fs::path& file) {
  const std::string text = io::readWholeFile(file);
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    io::failAtByte(file, e.byte, std::string("not valid JSON: ") + e.what());
  }
}

int runBatch(const std::vector<std::string>& args) {
  BatchArgs parsed;
  if (const std::string problem = parseArgs(args, parsed); !problem.empty()) {
    return usageError(batchCommand(), problem);
  }
  StepRegistry registry = StepRegistry::standard();
  std::vector<std::string> steps = registry.names();
  if (parsed.steps) {
    try {
      steps = registry.parseStepList(*parsed.steps);
    } catch (const pipeline::UnknownStepError& e) {
      return usageError(batchCommand(), e.what());
    }
  }
  if (parsed.json_report) {
    const fs::path folder = parsed.json_report->parent_path();
    if (!folder.empty() && !fs::is_directory(folder)) {
      std::cerr << "mapstation --batch: error: the folder of the --json report does not exist: " << folder.string() << "\n";
      return 1;
    }
  }

  pipeline::PipelineOptions options;
  if (parsed.config) {
    options.config = readConfig(*parsed.config);
    if (const std::string problem = options.validate(registry); !problem.empty()) {
      std::cerr << "mapstation --batch: error: " << parsed.config->string() << ": " << problem << "\n";
      return 1;
    }
  }
  session::Session session = session::loadSession(parsed.session);
  session::CommandStack stack;
  const pipeline::Pipeline pipeline(std::move(registry), options);

  std::string list;
  for (const auto& s : steps) list += (list.empty() ? "" : ", ") + s;
  std::cerr << "mapstation --batch: " << session.folder.string() << " (" << session.scans.size()
            << " scans): " << list << "\n";

  g_interrupted.store(false);
  const auto previous_handler = std::signal(SIGINT, onInterrupt);
  pipeline::ConsoleProgress progress(std::cerr, pipeline::ConsoleProgressOptions::forStderr(), &g_interrupted);
  const pipeline::PipelineResult result = pipeline.run(session, stack, steps, progress);
  std::signal(SIGINT, previous_handler == SIG_ERR ? SIG_DFL : previous_handler);

  std::cout << pipeline::summaryTable(result) << std::flush;
  if (parsed.json_report) {
    nlohmann::json report = pipeline::reportJson(result);
    report["session"] = session.folder.string();
    io::writeFileAtomically(*parsed.json_report, report.dump(2) + "\n");
  }
  if (const pipeline::StepOutcome* problem = result.firstProblem()) {
    std::cerr << "mapstation --batch: step " << problem->name << " "
              << (problem->status == pipeline::StepStatus::Cancelled ? "was cancelled" : "failed") << ": "
              << problem->message << "\n";
    if (result.count(pipeline::StepStatus::Succeeded) > 0) {
      std::cerr << "mapstation --batch: the session keeps the results of the steps before it\n";
    }
    return 1;
  }
  return 0;
}

const Command& batchCommand() {
  static const Command command{"--batch", "run processing steps on a session without the GUI", batchUsage(),
                               runBatch};
  return command;
}

[[maybe_unused]] const bool registered = registerCommand(batchCommand());

}  // namespace
}  // namespace mapstation::app
