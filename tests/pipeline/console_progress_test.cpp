// The console progress line: what it shows while a step runs and when it ends.
#include "mapstation/pipeline/console_progress.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <sstream>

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

}  // namespace
}  // namespace mapstation::pipeline
