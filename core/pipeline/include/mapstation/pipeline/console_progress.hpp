#pragma once
// Progress on a terminal: one line per step, redrawn in place while it runs
//   [2/6] odometry   42%  12.3 s elapsed, ETA 17.0 s  scan 168 of 400
// and finished with a newline:
//   [2/6] odometry  100%  done in 29.1 s
// When the stream is not a terminal (logs, CI) only the final line of each step is written, so
// the log is not filled with carriage returns.
#include <atomic>
#include <chrono>
#include <cstddef>
#include <mutex>
#include <ostream>
#include <string>

#include "mapstation/pipeline/progress.hpp"

namespace mapstation::pipeline {

struct ConsoleProgressOptions {
  // Redraw the line in place with '\r'. Off for pipes and log files.
  bool interactive = true;
  // Minimum time between redraws (unless the whole percent changes), so a step that reports
  // every point does not spend its time printing.
  double min_redraw_seconds = 0.1;
  // Longer lines are cut: a line that wraps cannot be redrawn in place.
  std::size_t max_line_length = 110;

  // interactive = whether stderr is a terminal.
  static ConsoleProgressOptions forStderr();
};

class ConsoleProgress : public Progress {
 public:
  // `cancel_flag` (optional, e.g. set by a SIGINT handler) is what cancelled() returns.
  explicit ConsoleProgress(std::ostream& out, ConsoleProgressOptions options = {},
                           const std::atomic<bool>* cancel_flag = nullptr);

  void report(double fraction, const std::string& text) override;
  bool cancelled() const override;
  void stepStarted(const std::string& step, std::size_t index, std::size_t count) override;
  void stepFinished(const std::string& step, StepStatus status, double seconds) override;

 private:
  using Clock = std::chrono::steady_clock;
  double elapsedSeconds() const;
  void draw(const std::string& line);  // caller holds mutex_

  std::ostream& out_;
  ConsoleProgressOptions options_;
  const std::atomic<bool>* cancel_flag_;
  std::mutex mutex_;
  std::string prefix_ = "[1/1] work";
  Clock::time_point started_ = Clock::now();
  Clock::time_point last_draw_{};
  int last_percent_ = -1;
  double last_fraction_ = 0.0;
  std::size_t drawn_length_ = 0;  // of the line now on screen, to blank what a shorter one leaves
};

}  // namespace mapstation::pipeline
