#pragma once
// The pipeline's Progress: core/common's Progress (report, iterations, cancel), which the
// capability libraries take, plus the hooks the Pipeline calls around each step. A step hands
// its Progress& straight to the library it adapts. The GUI polls its implementation from the main
// thread while a worker reports into it; the batch command prints one (ConsoleProgress).
#include <cstddef>
#include <string>

#include "mapstation/common/progress.hpp"
#include "mapstation/pipeline/step_status.hpp"

namespace mapstation::pipeline {

using common::Cancelled;
using common::Iteration;
using common::IterationAction;
using common::throwIfCancelled;

class Progress : public common::Progress {
 public:
  // Called by the Pipeline around each step it runs; `index` counts from 0 up to `count` - 1.
  virtual void stepStarted(const std::string& step, std::size_t index, std::size_t count) {}
  virtual void stepFinished(const std::string& step, StepStatus status, double seconds) {}
};

// Presents the [0, 1] of a sub-task as [begin, end] of a parent's range, e.g. reading the scans
// as the first 90 % of an export and writing the file as the rest. Cancel and iterations are
// forwarded (an iteration's fraction mapped like a report's).
class SubProgress : public Progress {
 public:
  SubProgress(Progress& parent, double begin, double end) : parent_(parent), begin_(begin), end_(end) {}
  void report(double fraction, const std::string& text) override { parent_.report(map(fraction), text); }
  bool cancelled() const override { return parent_.cancelled(); }
  IterationAction iteration(const Iteration& it) override {
    Iteration mapped = it;
    mapped.fraction = map(it.fraction);
    return parent_.iteration(mapped);
  }

 private:
  double map(double fraction) const {
    const double f = fraction < 0.0 ? 0.0 : (fraction > 1.0 ? 1.0 : fraction);
    return begin_ + f * (end_ - begin_);
  }
  Progress& parent_;
  double begin_, end_;
};

}  // namespace mapstation::pipeline
