#pragma once
// The vocabulary every result shares (Ceres' Solver::Summary in miniature): how the run ended,
// why in words, what was given and what was used, and where the time went, in seconds.
// Registration, pose graph, refine, odometry and planning results each keep their own detailed
// fields (and their own termination enums, which say more) and offer `run()` returning this, so
// a report, a log line or a panel can treat them alike.
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

namespace mapstation::common {

enum class RunStatus {
  NotRun,     // nothing was computed (the default)
  Converged,  // the solver met its tolerances
  Stopped,    // usable, but a budget (iterations, time) or a stall ended it before convergence
  Cancelled,  // the user stopped it; the result holds what was reached so far
  Failed,     // no usable result: bad input, too few points, numerical failure
};

inline const char* runStatusName(RunStatus status) {
  switch (status) {
    case RunStatus::NotRun: return "not run";
    case RunStatus::Converged: return "converged";
    case RunStatus::Stopped: return "stopped";
    case RunStatus::Cancelled: return "cancelled";
    case RunStatus::Failed: return "failed";
  }
  return "unknown";
}

struct RunSummary {
  RunStatus status = RunStatus::NotRun;
  std::string termination;           // the library's own reason ("max iterations", "stalled", ...)
  std::string message = "not run";   // for people
  // Given vs used: the budget allowed and what the run took (0 given: no budget / not iterative).
  int iterations_given = 0, iterations_used = 0;
  int threads_given = 0, threads_used = 0;
  double seconds = 0.0;                                   // wall time in all
  std::vector<std::pair<std::string, double>> phases;     // seconds per phase, in run order

  bool usable() const { return status == RunStatus::Converged || status == RunStatus::Stopped; }
  bool converged() const { return status == RunStatus::Converged; }

  // "converged (function tolerance), 12 of 50 iterations, 0.031 s: <message>"
  std::string brief() const {
    std::string out = runStatusName(status);
    if (!termination.empty()) out += " (" + termination + ")";
    char buffer[96];
    if (iterations_given > 0) {
      std::snprintf(buffer, sizeof buffer, ", %d of %d iterations", iterations_used, iterations_given);
      out += buffer;
    } else if (iterations_used > 0) {
      std::snprintf(buffer, sizeof buffer, ", %d iterations", iterations_used);
      out += buffer;
    }
    std::snprintf(buffer, sizeof buffer, ", %.3f s", seconds);
    out += buffer;
    if (!message.empty()) out += ": " + message;
    return out;
  }
};

}  // namespace mapstation::common
