#include "mapstation/pipeline/console_runner.hpp"

#include <atomic>
#include <csignal>
#include <ostream>

#include "mapstation/io/atomic_file.hpp"
#include "mapstation/io/error.hpp"
#include "mapstation/pipeline/console_progress.hpp"
#include "mapstation/pipeline/pipeline_report.hpp"
#include "mapstation/session/command.hpp"

namespace mapstation::pipeline {
namespace {

namespace fs = std::filesystem;

// Set by Ctrl-C; the running step sees it through Progress::cancelled() and stops cleanly.
std::atomic<bool> g_interrupted{false};
extern "C" void onConsoleInterrupt(int) { g_interrupted.store(true); }

// SIGINT -> g_interrupted while alive; the previous handler comes back after.
class InterruptGuard {
 public:
  InterruptGuard() : previous_(std::signal(SIGINT, onConsoleInterrupt)) { g_interrupted.store(false); }
  ~InterruptGuard() { std::signal(SIGINT, previous_ == SIG_ERR ? SIG_DFL : previous_); }
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;

 private:
  void (*previous_)(int);
};

nlohmann::json readConfig(const fs::path& file) {
  const std::string text = io::readWholeFile(file);
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    io::failAtByte(file, e.byte, std::string("not valid JSON: ") + e.what());
  }
}

}  // namespace

ConsoleRunResult runOnConsole(const ConsoleRun& run, std::ostream& out, std::ostream& err) {
  ConsoleRunResult outcome;
  StepRegistry registry = StepRegistry::standard();
  const std::vector<std::string> steps = run.steps.empty() ? registry.names() : run.steps;
  if (run.json_report) {
    const fs::path folder = run.json_report->parent_path();
    if (!folder.empty() && !fs::is_directory(folder)) {
      err << run.program << ": error: the folder of the --json report does not exist: " << folder.string() << "\n";
      outcome.exit_code = 1;
      return outcome;
    }
  }
  PipelineOptions options;
  options.save_after_each_step = run.save;
  options.config = run.config_file ? readConfig(*run.config_file) : run.config;
  if (const std::string problem = options.validate(registry); !problem.empty()) {
    err << run.program << ": error: " << (run.config_file ? run.config_file->string() + ": " : "") << problem << "\n";
    outcome.exit_code = 1;
    return outcome;
  }
  outcome.session = session::loadSession(run.session);
  session::Session& session = outcome.session;
  session::CommandStack stack;
  const Pipeline pipeline(std::move(registry), options);

  std::string list;
  for (const auto& s : steps) list += (list.empty() ? "" : ", ") + s;
  err << run.program << ": " << session.folder.string() << " (" << session.scans.size() << " scans): " << list << "\n";
  {
    InterruptGuard interrupt;
    ConsoleProgress progress(err, ConsoleProgressOptions::forStderr(), &g_interrupted);
    outcome.result = pipeline.run(session, stack, steps, progress);
  }
  out << summaryTable(outcome.result) << std::flush;
  if (run.json_report) {
    nlohmann::json report = reportJson(outcome.result);
    report["session"] = session.folder.string();
    io::writeFileAtomically(*run.json_report, report.dump(2) + "\n");
  }
  if (const StepOutcome* problem = outcome.result.firstProblem()) {
    err << run.program << ": step " << problem->name << " "
        << (problem->status == StepStatus::Cancelled ? "was cancelled" : "failed") << ": " << problem->message << "\n";
    if (run.save && outcome.result.count(StepStatus::Succeeded) > 0) {
      err << run.program << ": the session keeps the results of the steps before it\n";
    }
    outcome.exit_code = 1;
  }
  return outcome;
}

}  // namespace mapstation::pipeline
