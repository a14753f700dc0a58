#include "mapstation/pipeline/console_progress.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "mapstation/pipeline/format_duration.hpp"

namespace mapstation::pipeline {
namespace {

std::string percentText(double fraction) {
  char text[8];
  std::snprintf(text, sizeof(text), "%3d%%", static_cast<int>(std::floor(fraction * 100.0)));
  return text;
}

}  // namespace

ConsoleProgressOptions ConsoleProgressOptions::forStderr() {
  ConsoleProgressOptions options;
  options.interactive = ::isatty(STDERR_FILENO) == 1;
  return options;
}

ConsoleProgress::ConsoleProgress(std::ostream& out, ConsoleProgressOptions options,
                                 const std::atomic<bool>* cancel_flag)
    : out_(out), options_(options), cancel_flag_(cancel_flag) {}

bool ConsoleProgress::cancelled() const { return cancel_flag_ && cancel_flag_->load(); }

double ConsoleProgress::elapsedSeconds() const {
  return std::chrono::duration<double>(Clock::now() - started_).count();
}

void ConsoleProgress::stepStarted(const std::string& step, std::size_t index, std::size_t count) {
  std::lock_guard<std::mutex> lock(mutex_);
  prefix_ = "[" + std::to_string(index + 1) + "/" + std::to_string(count) + "] " + step;
  started_ = Clock::now();
  last_draw_ = Clock::time_point{};
  last_percent_ = -1;
  last_fraction_ = 0.0;
  drawn_length_ = 0;
  if (options_.interactive) draw(prefix_ + "  " + percentText(0.0) + "  starting");
}

void ConsoleProgress::report(double fraction, const std::string& text) {
  if (!std::isfinite(fraction)) fraction = 0.0;
  fraction = std::clamp(fraction, 0.0, 1.0);
  std::lock_guard<std::mutex> lock(mutex_);
  last_fraction_ = fraction;  // the final line of a failed step shows how far it got
  if (!options_.interactive) return;
  const auto now = Clock::now();
  const int percent = static_cast<int>(std::floor(fraction * 100.0));
  const double since_draw = std::chrono::duration<double>(now - last_draw_).count();
  if (percent == last_percent_ && since_draw < options_.min_redraw_seconds) return;
  last_percent_ = percent;

  const double elapsed = elapsedSeconds();
  std::string line = prefix_ + "  " + percentText(fraction) + "  " + formatDuration(elapsed) + " elapsed";
  // Below 1 % the extrapolation is mostly noise.
  if (fraction >= 0.01 && fraction < 1.0) {
    line += ", ETA " + formatDuration(elapsed * (1.0 - fraction) / fraction);
  }
  if (!text.empty()) line += "  " + text;
  draw(line);
  last_draw_ = now;
}

void ConsoleProgress::stepFinished(const std::string& step, StepStatus status, double seconds) {
  std::lock_guard<std::mutex> lock(mutex_);
  const double shown = status == StepStatus::Succeeded ? 1.0 : last_fraction_;
  std::string line = prefix_ + "  " + percentText(shown) + "  ";
  switch (status) {
    case StepStatus::Succeeded: line += "done in " + formatDuration(seconds); break;
    case StepStatus::Failed: line += "failed after " + formatDuration(seconds); break;
    case StepStatus::Cancelled: line += "cancelled after " + formatDuration(seconds); break;
    case StepStatus::Skipped: line += "skipped"; break;
  }
  if (options_.interactive) {
    draw(line);
  } else {
    out_ << line.substr(0, options_.max_line_length);
  }
  out_ << '\n' << std::flush;
  drawn_length_ = 0;
}

void ConsoleProgress::draw(const std::string& full_line) {
  const std::string line = full_line.substr(0, options_.max_line_length);
  out_ << '\r' << line;
  if (line.size() < drawn_length_) out_ << std::string(drawn_length_ - line.size(), ' ');
  out_ << std::flush;
  drawn_length_ = line.size();
}

}  // namespace mapstation::pipeline
