// The console progress line: what it shows while a step runs and when it ends.
#include "mapstation/pipeline/console_progress.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <sstream>
#include <vector>

#include "mapstation/common/run_summary.hpp"

#include "mapstation/pipeline/format_duration.hpp"

namespace mapstation::pipeline {
namespace {

ConsoleProgressOptions interactive() {
  ConsoleProgressOptions options;
  options.interactive = true;
  options.min_redraw_seconds = 0.0;
  return options;
}

TEST(FormatDurationTest, ReadsLikeAClock) {
  EXPECT_EQ(formatDuration(0.0), "0.0 s");
  EXPECT_EQ(formatDuration(12.34), "12.3 s");
  EXPECT_EQ(formatDuration(247.0), "4:07");
  EXPECT_EQ(formatDuration(3753.0), "1:02:33");
  EXPECT_EQ(formatDuration(-1.0), "-");
}

TEST(ConsoleProgressTest, OneUpdatingLinePerStepEndedByANewline) {
  std::ostringstream out;
  ConsoleProgress progress(out, interactive());
  progress.stepStarted("odometry", 1, 6);
  progress.report(0.5, "scan 5 of 10");
  const std::string running = out.str();
  EXPECT_NE(running.find("[2/6] odometry   50%"), std::string::npos) << running;
  EXPECT_NE(running.find("elapsed, ETA "), std::string::npos) << running;
  EXPECT_NE(running.find("scan 5 of 10"), std::string::npos) << running;
  EXPECT_EQ(running.find('\n'), std::string::npos) << "no newline while the step runs";

  progress.stepFinished("odometry", StepStatus::Succeeded, 2.0);
  const std::string done = out.str();
  EXPECT_EQ(std::count(done.begin(), done.end(), '\n'), 1);
  const std::string last_line = done.substr(done.rfind('\r') + 1);
  EXPECT_EQ(last_line.substr(0, last_line.find_last_not_of(" \n") + 1), "[2/6] odometry  100%  done in 2.0 s");
}

TEST(ConsoleProgressTest, AShorterLineBlanksTheRestOfTheLongerOne) {
  std::ostringstream out;
  ConsoleProgress progress(out, interactive());
  progress.stepStarted("loops", 0, 1);
  progress.report(0.1, "a rather long description of the work");
  const std::string long_segment = out.str().substr(out.str().rfind('\r'));
  const std::size_t long_end = out.str().size();
  progress.report(0.2, "short");
  const std::string short_segment = out.str().substr(long_end);
  EXPECT_NE(short_segment.find("short"), std::string::npos);
  EXPECT_EQ(short_segment.size(), long_segment.size()) << "the redraw covers the whole previous line";
  EXPECT_EQ(short_segment.back(), ' ');
}

TEST(ConsoleProgressTest, NotATerminalGetsOnlyTheFinalLine) {
  std::ostringstream out;
  ConsoleProgressOptions options;
  options.interactive = false;
  ConsoleProgress progress(out, options);
  progress.stepStarted("flatten", 4, 6);
  progress.report(0.37, "cells");
  EXPECT_EQ(out.str(), "");
  progress.stepFinished("flatten", StepStatus::Failed, 1.0);
  EXPECT_EQ(out.str(), "[5/6] flatten   37%  failed after 1.0 s\n");
}

TEST(ConsoleProgressTest, CancelFlagIsWhatCancelledReturns) {
  std::ostringstream out;
  std::atomic<bool> flag{false};
  ConsoleProgress progress(out, interactive(), &flag);
  EXPECT_FALSE(progress.cancelled());
  flag = true;
  EXPECT_TRUE(progress.cancelled());
  EXPECT_THROW(throwIfCancelled(progress), Cancelled);
  ConsoleProgress without_flag(out, interactive());
  EXPECT_FALSE(without_flag.cancelled());
}

TEST(SubProgressTest, MapsItsRangeIntoTheParents) {
  struct Last : Progress {
    void report(double f, const std::string&) override { fraction = f; }
    double fraction = -1.0;
  } parent;
  SubProgress sub(parent, 0.5, 0.9);
  sub.report(0.5, "");
  EXPECT_NEAR(parent.fraction, 0.7, 1e-12);
  sub.report(2.0, "");
  EXPECT_NEAR(parent.fraction, 0.9, 1e-12);
}

// A solver's iteration through the default hook: its fraction and message become a report, and
// a cancel answers Abort. Through a SubProgress the data arrives whole, the fraction mapped.
TEST(SubProgressTest, ForwardsIterationsWithTheirFractionMapped) {
  struct Parent : Progress {
    void report(double f, const std::string& t) override {
      fraction = f;
      text = t;
    }
    bool cancelled() const override { return stop; }
    double fraction = -1.0;
    std::string text;
    bool stop = false;
  } parent;
  Iteration it;
  it.solver = "posegraph";
  it.iteration = 3;
  it.cost = 12.5;
  it.lambda = 1e-4;
  it.fraction = 0.5;
  it.message = "iteration 3, chi2 12.500000";
  EXPECT_EQ(parent.iteration(it), IterationAction::Continue);
  EXPECT_EQ(parent.fraction, 0.5);
  EXPECT_EQ(parent.text, it.message);

  struct Keeper : Progress {
    IterationAction iteration(const Iteration& i) override {
      seen.push_back(i);
      return Progress::iteration(i);
    }
    std::vector<Iteration> seen;
  } keeper;
  SubProgress sub(keeper, 0.2, 0.6);
  EXPECT_EQ(sub.iteration(it), IterationAction::Continue);
  ASSERT_EQ(keeper.seen.size(), 1u);
  EXPECT_NEAR(keeper.seen[0].fraction, 0.4, 1e-12);
  EXPECT_EQ(keeper.seen[0].cost, 12.5);
  EXPECT_EQ(keeper.seen[0].lambda, 1e-4);
  EXPECT_EQ(keeper.seen[0].solver, "posegraph");

  parent.stop = true;
  SubProgress cancelled(parent, 0.0, 1.0);
  EXPECT_EQ(cancelled.iteration(it), IterationAction::Abort);
}

TEST(RunSummaryTest, BriefSaysHowItEndedGivenVsUsedAndTheTime) {
  common::RunSummary run;
  EXPECT_FALSE(run.usable());
  EXPECT_EQ(run.brief(), "not run, 0.000 s: not run");
  run.status = common::RunStatus::Stopped;
  run.termination = "max-iterations";
  run.message = "reached max_iterations = 50";
  run.iterations_given = 50;
  run.iterations_used = 50;
  run.seconds = 0.0314;
  EXPECT_TRUE(run.usable());
  EXPECT_FALSE(run.converged());
  EXPECT_EQ(run.brief(), "stopped (max-iterations), 50 of 50 iterations, 0.031 s: reached max_iterations = 50");
  EXPECT_STREQ(common::runStatusName(common::RunStatus::Cancelled), "cancelled");
}

}  // namespace
}  // namespace mapstation::pipeline
