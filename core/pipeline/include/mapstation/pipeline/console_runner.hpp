#pragma once
// Running processing steps from a terminal: what `mapstation --batch` and the per-step commands
// (`mapstation refine`, `mapstation flatten`) share. Loads the session, runs the steps through the
// Pipeline with a progress line on stderr (Ctrl-C cancels the running step: the session stays as
// saved after the last finished one), prints the summary table, writes the JSON report, and says
// what went wrong in one line.
#include <filesystem>
#include <iosfwd>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "mapstation/pipeline/pipeline.hpp"
#include "mapstation/session/session.hpp"

namespace mapstation::pipeline {

struct ConsoleRun {
  std::string program;             // the prefix of every message: "mapstation --batch"
  std::filesystem::path session;   // a session folder or its session.json
  std::vector<std::string> steps;  // registry names; empty: every step
  // Options by step name, merged over the session's settings for that step ...
  nlohmann::json config = nlohmann::json::object();
  // ... or read from this JSON file (then `config` is ignored); a problem names the file.
  std::optional<std::filesystem::path> config_file;
  std::optional<std::filesystem::path> json_report;  // the outcome of every step as JSON
  bool save = true;  // save the session after each step (off: the session on disk stays as it is)
};

struct ConsoleRunResult {
  int exit_code = 0;  // 0 every step succeeded, 1 bad input, a failed or a cancelled step
  PipelineResult result;
  session::Session session;  // as it is after the run (empty when it could not be loaded)
};

// Throws io::IoError for an unreadable session or config file (naming the file), as the commands
// report them; every other problem comes back as exit code 1 with its line on `err`.
ConsoleRunResult runOnConsole(const ConsoleRun& run, std::ostream& out, std::ostream& err);

}  // namespace mapstation::pipeline
