#pragma once
// How long-running work says where it is, and learns that the user wants it stopped. Every hook
// does nothing by default, so headless callers pass a plain `Progress{}` and core code never has
// to test for a missing one. The GUI polls its implementation from the main thread while a worker
// reports into it; the batch command prints one (ConsoleProgress).
#include <cstddef>
#include <stdexcept>
#include <string>

#include "mapstation/pipeline/step_status.hpp"

namespace mapstation::pipeline {

class Progress {
 public:
  virtual ~Progress() = default;

  // `fraction` of the current task in [0, 1]; `text` says what is being done ("scan 12 of 400").
  // Work may call this from a worker thread: implementations guard what their readers share.
  virtual void report(double fraction, const std::string& text) {}
  // Polled by the work between units; true asks it to stop by throwing Cancelled.
  virtual bool cancelled() const { return false; }

  // Called by the Pipeline around each step it runs; `index` counts from 0 up to `count` - 1.
  virtual void stepStarted(const std::string& step, std::size_t index, std::size_t count) {}
  virtual void stepFinished(const std::string& step, StepStatus status, double seconds) {}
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

// Presents the [0, 1] of a sub-task as [begin, end] of a parent's range, e.g. reading the scans
// as the first 90 % of an export and writing the file as the rest. Cancel is forwarded.
class SubProgress : public Progress {
 public:
  SubProgress(Progress& parent, double begin, double end) : parent_(parent), begin_(begin), end_(end) {}
  void report(double fraction, const std::string& text) override {
    const double f = fraction < 0.0 ? 0.0 : (fraction > 1.0 ? 1.0 : fraction);
    parent_.report(begin_ + f * (end_ - begin_), text);
  }
  bool cancelled() const override { return parent_.cancelled(); }

 private:
  Progress& parent_;
  double begin_, end_;
};

}  // namespace mapstation::pipeline
