#pragma once
// Runs processing steps in order on a session. For each step: take a snapshot, build and run the
// step on it, push its Command onto the CommandStack (one undo per step), save the session
// atomically. On a failure or a cancel it stops, leaving the session (in memory and on disk) as it
// was after the last good step. The GUI drives the same object: runStep() alone on a worker
// thread, then the main thread pushes the Command.
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "mapstation/pipeline/progress.hpp"
#include "mapstation/pipeline/step.hpp"
#include "mapstation/pipeline/step_registry.hpp"
#include "mapstation/session/command.hpp"
#include "mapstation/session/session.hpp"

namespace mapstation::pipeline {

struct PipelineOptions {
  // Options by step name (e.g. the --config file): {"odometry": {...}, "loops": {...}}. Each
  // object is merged over the session's settings for that step (JSON merge patch: a key given
  // here wins, a null removes the session's value).
  nlohmann::json config = nlohmann::json::object();
  // Save after every applied step, so a crash or a failure later keeps the work already done.
  // Off for callers that decide themselves when to save (the GUI, in-memory tests).
  bool save_after_each_step = true;

  // Empty when valid; otherwise why not (config not an object, unknown step, value not an object).
  std::string validate(const StepRegistry& registry) const;
};

struct StepOutcome {
  std::string name;
  StepStatus status = StepStatus::Skipped;
  double seconds = 0.0;   // wall time of building, running, applying and saving
  std::string message;    // why it failed, was cancelled or skipped; empty on success
  StepSummary summary;    // what the step reported (empty unless it succeeded)
  nlohmann::json options = nlohmann::json::object();  // as the step saw them
};

struct PipelineResult {
  std::vector<StepOutcome> steps;  // one per requested step, in the order they run

  bool ok() const;  // every step succeeded
  // The failed or cancelled step that stopped the run; nullptr when none did.
  const StepOutcome* firstProblem() const;
  std::size_t count(StepStatus status) const;
  double totalSeconds() const;
};

// A step run on its own, without touching any session: the outcome, and the Command to push when
// it succeeded.
struct StepRun {
  StepOutcome outcome;
  std::unique_ptr<session::Command> command;
};

class Pipeline {
 public:
  // Throws std::invalid_argument when options.validate() reports a problem.
  explicit Pipeline(StepRegistry registry = StepRegistry::standard(), PipelineOptions options = {});

  const StepRegistry& registry() const { return registry_; }
  const PipelineOptions& options() const { return options_; }

  // The options a step gets: session.settings[step] merged with options().config[step].
  // Throws std::invalid_argument when the session's setting for the step is not an object.
  nlohmann::json optionsFor(const std::string& step, const session::Session& session) const;

  // Builds and runs one step on a snapshot. Never throws for the step's own problems: they come
  // back as a Failed or Cancelled outcome.
  StepRun runStep(const std::string& step, const session::Session& snapshot, Progress& progress) const;

  // Runs `steps` (names of the registry, in the order given) on `session`. Every step is built
  // first, so an unimplemented step or invalid options fail the run before any work starts.
  PipelineResult run(session::Session& session, session::CommandStack& stack,
                     const std::vector<std::string>& steps, Progress& progress) const;

 private:
  StepRegistry registry_;
  PipelineOptions options_;
};

}  // namespace mapstation::pipeline
