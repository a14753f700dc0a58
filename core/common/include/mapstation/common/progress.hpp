#pragma once
// How long-running work says where it is, hands over each solver iteration as data, and learns
// that the user wants it stopped (Ceres' IterationCallback and interactive_slam's progress
// interface in one). Every hook does nothing by default, so headless callers pass nothing (a null
// Progress*) or a plain `Progress{}`, and core code never has to test for a missing hook.
// The pipeline's Progress (core/pipeline) adds the step hooks on top; the GUI's implementation
// keeps the iterations for the pose-graph panel's cost plot; the console one prints the text.
#include <stdexcept>
#include <string>

namespace mapstation::common {

// One iteration of an iterative solver (pose graph LM, multiview NDT), as the solver saw it.
// Fields a solver does not have stay at their defaults (0, true, "").
struct Iteration {
  std::string solver;          // "posegraph", "refine", ...: who is iterating
  int iteration = 0;           // 1-based
  int max_iterations = 0;      // the budget given; 0 when there is none
  double cost_before = 0.0;    // at the start of the iteration
  double cost = 0.0;           // after it: the cost kept (== cost_before when the step was rejected)
  double step_size = 0.0;      // norm of the step tried (the solver's own measure, see its docs)
  double lambda = 0.0;         // Levenberg-Marquardt damping of the step (0 for undamped solvers)
  bool step_accepted = true;
  double seconds = 0.0;        // wall time of this iteration
  // Of the whole task in [0, 1] (iteration / max_iterations for a solver with a budget), and one
  // line for people ("iteration 3, chi2 12.5"); the default Progress::iteration reports both.
  double fraction = 0.0;
  std::string message;
};

// What the work should do after an iteration (Ceres' CallbackReturnType).
enum class IterationAction {
  Continue,
  Abort,                  // stop; the result says the user stopped it (cancelled / user abort)
  TerminateSuccessfully,  // stop and call the result good (solvers that support it)
};

class Progress {
 public:
  virtual ~Progress() = default;

  // `fraction` of the current task in [0, 1]; `text` says what is being done ("scan 12 of 400").
  // Work may call this from a worker thread: implementations guard what their readers share.
  virtual void report(double fraction, const std::string& text) {}
  // Polled by the work between units; true asks it to stop (by throwing Cancelled, or for a
  // solver by ending with its cancelled / user-abort termination).
  virtual bool cancelled() const { return false; }
  // Called by a solver after each iteration. The default reports the iteration's fraction and
  // message and stops when cancelled(); overrides that keep the data call it too.
  virtual IterationAction iteration(const Iteration& it) {
    report(it.fraction, it.message);
    return cancelled() ? IterationAction::Abort : IterationAction::Continue;
  }
};

// Thrown by work that noticed Progress::cancelled(); the Pipeline turns it into
// StepStatus::Cancelled, so a cancel is never mistaken for a failure.
class Cancelled : public std::runtime_error {
 public:
  Cancelled() : std::runtime_error("cancelled") {}
};

inline void throwIfCancelled(const Progress& progress) {
  if (progress.cancelled()) throw Cancelled();
}
// For the optional Progress* of the capability libraries.
inline void throwIfCancelled(const Progress* progress) {
  if (progress && progress->cancelled()) throw Cancelled();
}
inline void report(Progress* progress, double fraction, const std::string& text) {
  if (progress) progress->report(fraction, text);
}

}  // namespace mapstation::common
