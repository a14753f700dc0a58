#include "mapstation/pipeline/pipeline.hpp"

#include <chrono>
#include <stdexcept>

namespace mapstation::pipeline {
namespace {

using session::CommandStack;
using session::Session;

class Stopwatch {
 public:
  double seconds() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }

 private:
  using Clock = std::chrono::steady_clock;
  Clock::time_point start_ = Clock::now();
};

// Runs a built step; every problem of the step becomes the outcome, nothing escapes.
StepRun runBuilt(Step& step, const std::string& name, const Session& snapshot, Progress& progress) {
  StepRun run;
  run.outcome.name = name;
  try {
    run.outcome.options = step.options();
    StepResult result = step.run(snapshot, progress);
    run.outcome.status = StepStatus::Succeeded;
    run.outcome.summary = std::move(result.summary);
    run.command = std::move(result.command);
  } catch (const Cancelled&) {
    run.outcome.status = StepStatus::Cancelled;
    run.outcome.message = "step " + name + " was cancelled";
  } catch (const std::exception& e) {
    run.outcome.status = StepStatus::Failed;
    run.outcome.message = e.what();
  } catch (...) {
    run.outcome.status = StepStatus::Failed;
    run.outcome.message = "step " + name + " threw an unknown exception";
  }
  return run;
}

// Builds a step, or says why it cannot be built in the outcome (nullptr then).
std::unique_ptr<Step> build(const Pipeline& pipeline, const std::string& name, const Session& session,
                            StepOutcome& outcome) {
  try {
    outcome.options = pipeline.optionsFor(name, session);
    return pipeline.registry().create(name, outcome.options);
  } catch (const StepNotImplemented& e) {
    outcome.message = e.what();  // exactly "step NAME is not implemented yet"
  } catch (const UnknownStepError& e) {
    outcome.message = e.what();
  } catch (const std::exception& e) {
    outcome.message = "invalid options for step " + name + ": " + e.what();
  }
  outcome.status = StepStatus::Failed;
  return nullptr;
}

// Puts the session back to `snapshot` when undoing a Command failed (last resort). The revisions move forward
// (never back), so every view re-reads what might have changed.
void restore(Session& session, const Session& snapshot) {
  const auto folder = session.folder;
  auto revisions = session.revisions;
  session = snapshot;
  session.folder = folder;
  for (auto* r : {&revisions.scans, &revisions.poses, &revisions.edges, &revisions.loops,
                  &revisions.grid, &revisions.plan, &revisions.settings}) {
    ++*r;
  }
  session.revisions = revisions;
}

void skipRest(PipelineResult& result, std::size_t from, const std::string& why) {
  for (std::size_t i = from; i < result.steps.size(); ++i) {
    result.steps[i].status = StepStatus::Skipped;
    result.steps[i].message = why;
  }
}

}  // namespace

std::string PipelineOptions::validate(const StepRegistry& registry) const {
  if (!config.is_object()) return "the step configuration must be a JSON object keyed by step name";
  for (const auto& [name, value] : config.items()) {
    if (!registry.contains(name)) {
      return "the configuration names an unknown step '" + name + "'; valid steps: " + registry.namesText();
    }
    if (!value.is_object()) return "the configuration of step " + name + " must be a JSON object";
  }
  return {};
}

bool PipelineResult::ok() const { return count(StepStatus::Succeeded) == steps.size(); }

const StepOutcome* PipelineResult::firstProblem() const {
  for (const auto& step : steps) {
    if (step.status == StepStatus::Failed || step.status == StepStatus::Cancelled) return &step;
  }
  return nullptr;
}

std::size_t PipelineResult::count(StepStatus status) const {
  std::size_t n = 0;
  for (const auto& step : steps) n += step.status == status ? 1 : 0;
  return n;
}

double PipelineResult::totalSeconds() const {
  double total = 0.0;
  for (const auto& step : steps) total += step.seconds;
  return total;
}

Pipeline::Pipeline(StepRegistry registry, PipelineOptions options)
    : registry_(std::move(registry)), options_(std::move(options)) {
  if (const std::string problem = options_.validate(registry_); !problem.empty()) {
    throw std::invalid_argument(problem);
  }
}

nlohmann::json Pipeline::optionsFor(const std::string& step, const Session& session) const {
  nlohmann::json options = nlohmann::json::object();
  if (session.settings.is_object()) {
    if (const auto it = session.settings.find(step); it != session.settings.end() && !it->is_null()) {
      if (!it->is_object()) {
        throw std::invalid_argument("the session setting '" + step + "' must be a JSON object");
      }
      options = *it;
    }
  }
  if (const auto it = options_.config.find(step); it != options_.config.end()) options.merge_patch(*it);
  return options;
}

StepRun Pipeline::runStep(const std::string& step, const Session& snapshot, Progress& progress) const {
  const Stopwatch watch;
  StepRun run;
  run.outcome.name = step;
  if (auto built = build(*this, step, snapshot, run.outcome)) {
    run = runBuilt(*built, step, snapshot, progress);
  }
  run.outcome.seconds = watch.seconds();
  return run;
}

PipelineResult Pipeline::run(Session& session, CommandStack& stack, const std::vector<std::string>& steps,
                             Progress& progress) const {
  PipelineResult result;
  result.steps.resize(steps.size());
  for (std::size_t i = 0; i < steps.size(); ++i) result.steps[i].name = steps[i];

  // Build everything first: an unimplemented step or a bad option should not surface only after
  // hours of odometry.
  std::vector<std::unique_ptr<Step>> built(steps.size());
  for (std::size_t i = 0; i < steps.size(); ++i) {
    built[i] = build(*this, steps[i], session, result.steps[i]);
    if (!built[i]) {
      const std::string failed = result.steps[i].message;
      for (std::size_t j = 0; j < steps.size(); ++j) {
        if (j == i) continue;
        result.steps[j].status = StepStatus::Skipped;
        result.steps[j].message = "not run: step " + steps[i] + " cannot be built";
      }
      return result;
    }
  }

  for (std::size_t i = 0; i < steps.size(); ++i) {
    StepOutcome& outcome = result.steps[i];
    if (progress.cancelled()) {
      outcome.status = StepStatus::Cancelled;
      outcome.message = "cancelled before step " + steps[i] + " started";
      skipRest(result, i + 1, "not run: the run was cancelled");
      break;
    }
    const Stopwatch watch;
    // The step reads this copy only, so whatever happens the live session is untouched until
    // its Command is pushed. Copying is cheap: scans are metadata, the points stay on disk.
    const Session snapshot = session;
    progress.stepStarted(steps[i], i, steps.size());
    StepRun run = runBuilt(*built[i], steps[i], snapshot, progress);
    outcome = std::move(run.outcome);

    if (outcome.status == StepStatus::Succeeded && run.command) {
      bool pushed = false;
      try {
        stack.push(session, std::move(run.command));
        pushed = true;
        if (options_.save_after_each_step) {
          session::saveSession(session);
          stack.markClean();
        }
      } catch (const std::exception& e) {
        outcome.status = StepStatus::Failed;
        outcome.summary = {};
        if (!pushed) {
          // CommandStack::push pushes nothing when apply throws, and apply validates before it
          // changes anything, so the session is as it was.
          outcome.message = "applying the result of step " + steps[i] + " failed: " + e.what();
        } else {
          // The file on disk is still the one after the previous step; match it in memory too.
          try {
            stack.undo(session);
          } catch (const std::exception&) {
            restore(session, snapshot);
          }
          outcome.message = "saving the session after step " + steps[i] + " failed (" + e.what() +
                            "); the step's result was undone";
        }
      }
    }
    outcome.seconds = watch.seconds();
    progress.stepFinished(steps[i], outcome.status, outcome.seconds);

    if (outcome.status != StepStatus::Succeeded) {
      skipRest(result, i + 1,
               "not run: step " + steps[i] +
                   (outcome.status == StepStatus::Cancelled ? " was cancelled" : " failed"));
      break;
    }
  }
  return result;
}

}  // namespace mapstation::pipeline
