#pragma once
// Background work for the GUI. A BackgroundTask runs one function on a worker thread with a
// Progress the UI thread polls every frame (fraction, text, elapsed time) and a cancel flag. The
// JobRunner runs a pipeline Step that way on a snapshot of the session; when it is done the UI
// thread takes the result and pushes its Command — refused when the session moved meanwhile, so
// a stale optimisation never overwrites newer edits. One step is one undo.
#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "mapstation/pipeline/pipeline.hpp"
#include "mapstation/pipeline/progress.hpp"
#include "mapstation/session/command.hpp"
#include "mapstation/session/session.hpp"

namespace mapstation::gui {

struct TaskProgress {
  std::string name;
  double fraction = 0.0;
  std::string text;
  double elapsed_seconds = 0.0;
  bool running = false;
  bool cancel_requested = false;
  std::uint64_t reports = 0;  // how many times the work reported (tests watch it advance)
  std::uint64_t run = 0;      // bumped by every start, so a reader knows a new task began
};

class BackgroundTask {
 public:
  BackgroundTask() = default;
  ~BackgroundTask();  // cancels and waits
  BackgroundTask(const BackgroundTask&) = delete;
  BackgroundTask& operator=(const BackgroundTask&) = delete;

  // False when a task is still running. `work` may throw; the message is kept in error().
  bool start(std::string name, std::function<void(pipeline::Progress&)> work);
  bool running() const { return running_.load(); }
  // True once after a task ended (the UI thread's cue to collect its result).
  bool takeFinished();
  bool hasFinished() const { return finished_.load(); }  // finished, not yet taken
  void cancel() { cancel_.store(true); }
  void wait();
  TaskProgress progress() const;
  std::string error() const;  // "" when the last task ended normally
  // Every text the current (or last) task reported, from index `first` on: a panel that polls
  // once a frame still sees each iteration of a fast solver (the pose-graph cost plot).
  std::vector<std::string> reportsSince(std::size_t first) const;
  // Every solver iteration the current (or last) task reported, from index `first` on.
  std::vector<common::Iteration> iterationsSince(std::size_t first) const;

 private:
  class Reporter;
  mutable std::mutex mutex_;
  std::thread thread_;
  std::atomic<bool> running_{false}, cancel_{false}, finished_{false};
  std::string name_, text_, error_;
  double fraction_ = 0.0;
  std::uint64_t reports_ = 0, run_ = 0;
  std::vector<std::string> texts_;  // at most kMaxTexts per task
  std::vector<common::Iteration> iterations_;  // likewise
  std::chrono::steady_clock::time_point started_{};
  double elapsed_at_end_ = 0.0;
};

struct FinishedStep {
  pipeline::StepOutcome outcome;                // status, message, summary, seconds
  std::unique_ptr<session::Command> command;    // null unless it succeeded with a change
  session::Revisions inputs;                    // the revisions of the snapshot it ran on
  nlohmann::json settings_read;                 // the settings it read, as they were (step_inputs.hpp)
};

class JobRunner {
 public:
  explicit JobRunner(pipeline::Pipeline pipeline);
  JobRunner();  // StepRegistry::standard(), no saving (the GUI saves when the operator says)

  const pipeline::Pipeline& pipeline() const { return pipeline_; }
  // Starts `step` on a copy of `session`. Returns "" when started, else why not (a job is
  // running, the step is unknown or not built yet).
  std::string start(const std::string& step, const session::Session& session);
  // The same with options for this run only, merged over the session's settings for the step in
  // the snapshot (JSON merge patch), e.g. {"loop": 3} for the loop Align re-registers. The
  // snapshot keeps the session's revisions, so a result is still refused when the session moved.
  std::string start(const std::string& step, const session::Session& session, const nlohmann::json& run_options);
  bool running() const { return task_.running(); }
  // Running, or finished with its result waiting for the next frame to apply (or refuse) it.
  bool busy() const { return task_.running() || task_.hasFinished(); }
  TaskProgress progress() const { return task_.progress(); }
  std::vector<std::string> reportsSince(std::size_t first) const { return task_.reportsSince(first); }
  std::vector<common::Iteration> iterationsSince(std::size_t first) const { return task_.iterationsSince(first); }
  void cancel() { task_.cancel(); }
  void wait() { task_.wait(); }
  // The finished step, once; nullopt while running or when nothing finished since.
  std::optional<FinishedStep> takeFinished();

 private:
  pipeline::Pipeline pipeline_;
  std::mutex mutex_;
  std::optional<FinishedStep> result_;
  // Last, so it is destroyed first: ~BackgroundTask joins a worker that still locks mutex_ and
  // writes result_.
  BackgroundTask task_;
};

// Pushes a finished step's Command on the UI thread. Returns "" when applied (or when there was
// nothing to apply), else why it was refused: the step failed or was cancelled, or a part of the
// session it read or replaces changed since its snapshot ("the grid changed while flatten ran;
// its result was not applied (run it again)"). Edits of other parts are kept beside its result.
std::string applyFinishedStep(session::Session& session, session::CommandStack& stack, FinishedStep& finished);

}  // namespace mapstation::gui
