#pragma once
// A processing step (odometry, loop proposal, pose graph, ...): built from its options, it reads
// a snapshot of the session taken when it starts and returns what it would change as a Command,
// plus a summary. It never mutates the session, so the same Step runs on a GUI worker thread
// (the main thread pushes the Command later, one undo per step) and in `mapstation --batch`.
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "mapstation/pipeline/progress.hpp"
#include "mapstation/session/command.hpp"
#include "mapstation/session/session.hpp"

namespace mapstation::pipeline {

struct Timing {
  std::string phase;  // e.g. "registration", "solve"
  double seconds = 0.0;
};

// What a step says about its work: one line for the summary table, the figures behind it for the
// JSON report (e.g. {"scans": 400, "final_cost": 12.5}), and where the time went.
struct StepSummary {
  std::string text;
  nlohmann::json figures = nlohmann::json::object();
  std::vector<Timing> timings;
};

struct StepResult {
  // The change to the session; nullptr when there is nothing to change.
  std::unique_ptr<session::Command> command;
  StepSummary summary;
};

class Step {
 public:
  virtual ~Step() = default;
  virtual std::string name() const = 0;
  // The options in force, defaults filled in, for the report ("what actually ran").
  virtual nlohmann::json options() const = 0;
  // Throws Cancelled when progress.cancelled() turns true, any std::exception on failure.
  virtual StepResult run(const session::Session& snapshot, Progress& progress) = 0;
};

// Builds a Step from its options (a JSON object, possibly empty). Throws (std::invalid_argument)
// for invalid options, so a bad configuration is refused before any work starts.
using StepFactory = std::function<std::unique_ptr<Step>(const nlohmann::json& options)>;

}  // namespace mapstation::pipeline
