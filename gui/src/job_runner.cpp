#include "mapstation/gui/job_runner.hpp"

#include "mapstation/gui/step_inputs.hpp"

namespace mapstation::gui {
namespace {
constexpr std::size_t kMaxTexts = 100000;  // progress texts kept per task (a few MB at most)
}  // namespace

// The Progress the work reports into: guarded text, atomic cancel.
class BackgroundTask::Reporter : public pipeline::Progress {
 public:
  explicit Reporter(BackgroundTask& task) : task_(task) {}
  void report(double fraction, const std::string& text) override {
    std::lock_guard<std::mutex> lock(task_.mutex_);
    task_.fraction_ = fraction < 0 ? 0 : (fraction > 1 ? 1 : fraction);
    task_.text_ = text;
    ++task_.reports_;
    if (task_.texts_.size() < kMaxTexts) task_.texts_.push_back(text);
  }
  bool cancelled() const override { return task_.cancel_.load(); }
  // Solver iterations are kept as data (the pose-graph cost plot), then reported as text.
  common::IterationAction iteration(const common::Iteration& it) override {
    {
      std::lock_guard<std::mutex> lock(task_.mutex_);
      if (task_.iterations_.size() < kMaxTexts) task_.iterations_.push_back(it);
    }
    return pipeline::Progress::iteration(it);
  }

 private:
  BackgroundTask& task_;
};

BackgroundTask::~BackgroundTask() {
  cancel();
  wait();
}

bool BackgroundTask::start(std::string name, std::function<void(pipeline::Progress&)> work) {
  if (running_.load()) return false;
  if (thread_.joinable()) thread_.join();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    name_ = std::move(name);
    text_ = "starting";
    error_.clear();
    fraction_ = 0.0;
    reports_ = 0;
    ++run_;
    texts_.clear();
    iterations_.clear();
    started_ = std::chrono::steady_clock::now();
  }
  cancel_.store(false);
  finished_.store(false);
  running_.store(true);
  thread_ = std::thread([this, work = std::move(work)] {
    Reporter reporter(*this);
    std::string error;
    try {
      work(reporter);
    } catch (const pipeline::Cancelled&) {
      error = "cancelled";
    } catch (const std::exception& e) {
      error = e.what();
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      error_ = error;
      elapsed_at_end_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
    }
    running_.store(false);
    finished_.store(true);
  });
  return true;
}

bool BackgroundTask::takeFinished() { return finished_.exchange(false); }

void BackgroundTask::wait() {
  if (thread_.joinable()) thread_.join();
}

TaskProgress BackgroundTask::progress() const {
  std::lock_guard<std::mutex> lock(mutex_);
  TaskProgress p;
  p.name = name_;
  p.fraction = fraction_;
  p.text = text_;
  p.running = running_.load();
  p.cancel_requested = cancel_.load();
  p.reports = reports_;
  p.run = run_;
  p.elapsed_seconds = p.running ? std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count()
                                : elapsed_at_end_;
  return p;
}

std::vector<std::string> BackgroundTask::reportsSince(std::size_t first) const {
  std::lock_guard<std::mutex> lock(mutex_);
  if (first >= texts_.size()) return {};
  return std::vector<std::string>(texts_.begin() + static_cast<std::ptrdiff_t>(first), texts_.end());
}

std::vector<common::Iteration> BackgroundTask::iterationsSince(std::size_t first) const {
  std::lock_guard<std::mutex> lock(mutex_);
  if (first >= iterations_.size()) return {};
  return std::vector<common::Iteration>(iterations_.begin() + static_cast<std::ptrdiff_t>(first), iterations_.end());
}

std::string BackgroundTask::error() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return error_;
}

namespace {
pipeline::Pipeline guiPipeline() {
  pipeline::PipelineOptions options;
  options.save_after_each_step = false;
  return pipeline::Pipeline(pipeline::StepRegistry::standard(), options);
}
}  // namespace

JobRunner::JobRunner() : pipeline_(guiPipeline()) {}
JobRunner::JobRunner(pipeline::Pipeline pipeline) : pipeline_(std::move(pipeline)) {}

std::string JobRunner::start(const std::string& step, const session::Session& session) {
  return start(step, session, nlohmann::json::object());
}

std::string JobRunner::start(const std::string& step, const session::Session& session, const nlohmann::json& run_options) {
  if (task_.running()) return "a job is running already (" + task_.progress().name + ")";
  if (!pipeline_.registry().contains(step)) return "unknown step '" + step + "'";
  if (!pipeline_.registry().isImplemented(step)) return "step " + step + " is not implemented yet";
  // The snapshot is a copy the worker owns: the UI keeps editing its session meanwhile.
  auto copy = std::make_shared<session::Session>(session);
  if (!run_options.empty()) {
    if (!copy->settings.is_object()) copy->settings = nlohmann::json::object();
    copy->settings[step].merge_patch(run_options);
  }
  std::shared_ptr<const session::Session> snapshot = std::move(copy);
  // The settings the step reads as the session holds them (not merged with the run's options), so
  // the check on its return compares like with like.
  nlohmann::json settings = settingsRead(step, session);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    result_.reset();
  }
  task_.start(step, [this, step, snapshot, settings = std::move(settings)](pipeline::Progress& progress) {
    pipeline::StepRun run = pipeline_.runStep(step, *snapshot, progress);
    FinishedStep finished{std::move(run.outcome), std::move(run.command), snapshot->revisions, settings};
    std::lock_guard<std::mutex> lock(mutex_);
    result_ = std::move(finished);
  });
  return {};
}

std::optional<FinishedStep> JobRunner::takeFinished() {
  if (task_.running() || !task_.takeFinished()) return std::nullopt;
  task_.wait();
  std::lock_guard<std::mutex> lock(mutex_);
  std::optional<FinishedStep> out = std::move(result_);
  result_.reset();
  if (!out) {
    // runStep never throws for the step's own problems; anything else lands here.
    FinishedStep failed;
    failed.outcome.name = task_.progress().name;
    failed.outcome.status = pipeline::StepStatus::Failed;
    failed.outcome.message = task_.error().empty() ? "the job ended without a result" : task_.error();
    out = std::move(failed);
  }
  return out;
}

std::string applyFinishedStep(session::Session& session, session::CommandStack& stack, FinishedStep& finished) {
  const auto& o = finished.outcome;
  if (o.status == pipeline::StepStatus::Cancelled) return o.name + " was cancelled";
  if (o.status != pipeline::StepStatus::Succeeded) return o.name + " failed: " + o.message;
  // Refused only when something the step read (or replaces) changed meanwhile (step_inputs.hpp).
  if (const std::string changed = changedInputs(o.name, finished.inputs, finished.settings_read, session); !changed.empty()) {
    return changed + " changed while " + o.name + " ran; its result was not applied (run it again)";
  }
  if (!finished.command) return {};
  try {
    stack.push(session, std::move(finished.command));
  } catch (const std::exception& e) {
    return o.name + ": its result does not fit the session: " + e.what();
  }
  return {};
}

}  // namespace mapstation::gui
