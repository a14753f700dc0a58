// The Pipeline with fake, test-only steps: saving after each good step, stopping on failure and
// cancel with the session as after the last good step, one undo per step, options and the exact
// message of steps that are not implemented yet.
#include "mapstation/pipeline/pipeline.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <stdexcept>

#include "mapstation/pipeline/pipeline_report.hpp"
#include "test_data.hpp"
#include "tiny_session.hpp"

namespace mapstation::pipeline {
namespace {

using session::PoseSet;
using session::Session;

// Moves every scan's odometry pose (or its initial pose when it has none yet) by `dx` along x.
class ShiftStep : public Step {
 public:
  ShiftStep(std::string name, const nlohmann::json& options) : name_(std::move(name)) {
    if (options.contains("dx")) {
      if (!options["dx"].is_number()) throw std::invalid_argument("dx must be a number");
      dx_ = options["dx"].get<double>();
    }
  }
  std::string name() const override { return name_; }
  nlohmann::json options() const override { return {{"dx", dx_}}; }
  StepResult run(const Session& snapshot, Progress& progress) override {
    session::SessionPatch patch;
    for (const auto& scan : snapshot.scans) {
      geometry::Pose3 pose = scan.odometry ? *scan.odometry : *scan.initial;
      pose.translation().x() += dx_;
      patch.poses[PoseSet::Odometry][scan.id] = pose;
      progress.report(0.5, "shifting");
    }
    StepResult result;
    result.command = session::makePatchCommand(name_, std::move(patch));
    result.summary.text = "shifted " + std::to_string(snapshot.scans.size()) + " scans";
    result.summary.figures = {{"scans", snapshot.scans.size()}, {"dx", dx_}};
    result.summary.timings = {{"shift", 0.001}};
    return result;
  }

 private:
  std::string name_;
  double dx_ = 1.0;
};

class FailingStep : public Step {
 public:
  std::string name() const override { return "broken"; }
  nlohmann::json options() const override { return nlohmann::json::object(); }
  StepResult run(const Session&, Progress&) override { throw std::runtime_error("fake failure"); }
};

// Ten units of work, polling cancel between them; counts the units it finished.
class SlowStep : public Step {
 public:
  explicit SlowStep(int* units_done) : units_done_(units_done) {}
  std::string name() const override { return "slow"; }
  nlohmann::json options() const override { return nlohmann::json::object(); }
  StepResult run(const Session& snapshot, Progress& progress) override {
    for (int i = 0; i < 10; ++i) {
      throwIfCancelled(progress);
      ++*units_done_;
      progress.report((i + 1) / 10.0, "unit " + std::to_string(i + 1));
    }
    session::SessionPatch patch;
    patch.plan = "never.csv";
    StepResult result;
    result.command = session::makePatchCommand("slow", std::move(patch));
    result.summary.text = "done";
    return result;
  }

 private:
  int* units_done_;
};

// Cancels after `cancel_after` reports; records the session file as it is when each step starts.
class RecordingProgress : public Progress {
 public:
  explicit RecordingProgress(std::filesystem::path folder, int cancel_after = -1)
      : folder_(std::move(folder)), cancel_after_(cancel_after) {}
  void report(double, const std::string&) override { ++reports; }
  bool cancelled() const override { return cancel_after_ >= 0 && reports >= cancel_after_; }
  void stepStarted(const std::string& step, std::size_t index, std::size_t count) override {
    started.push_back(step + " " + std::to_string(index) + "/" + std::to_string(count));
    on_disk_at_start.push_back(session::loadSession(folder_));
  }
  void stepFinished(const std::string& step, StepStatus status, double) override {
    finished.push_back(step + " " + stepStatusName(status));
  }

  int reports = 0;
  std::vector<std::string> started, finished;
  std::vector<Session> on_disk_at_start;

 private:
  std::filesystem::path folder_;
  int cancel_after_;
};

StepRegistry fakeRegistry(int* slow_units) {
  StepRegistry registry({"first", "second"});
  registry.implement("first", [](const nlohmann::json& o) { return std::make_unique<ShiftStep>("first", o); });
  registry.implement("second", [](const nlohmann::json& o) { return std::make_unique<ShiftStep>("second", o); });
  registry.add("broken", [](const nlohmann::json&) { return std::make_unique<FailingStep>(); });
  registry.add("slow", [slow_units](const nlohmann::json&) { return std::make_unique<SlowStep>(slow_units); });
  return registry;
}

double odometryX(const Session& s, std::size_t k) { return s.scans.at(k).odometry->translation().x(); }

std::string fileText(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

struct PipelineOnDisk : ::testing::Test {
  void SetUp() override {
    folder = test::freshTempDir("pipeline_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    test::writeTinySession(folder, 3);
    session = session::loadSession(folder);
  }
  std::filesystem::path folder;
  Session session;
  session::CommandStack stack;
  int slow_units = 0;
};

TEST(StepRegistryTest, CanonicalNamesInOrder) {
  EXPECT_EQ(canonicalStepNames(),
            (std::vector<std::string>{"odometry", "loops", "posegraph", "refine", "flatten", "plan"}));
  EXPECT_EQ(StepRegistry::standard().names(), canonicalStepNames());
  EXPECT_EQ(StepRegistry::standard().namesText(), "odometry, loops, posegraph, refine, flatten, plan");
}

TEST(StepRegistryTest, EveryUnimplementedStepFailsWithTheExactMessage) {
  const StepRegistry registry(canonicalStepNames());  // names only, nothing implemented
  const Pipeline pipeline(registry, {});
  Session empty;
  for (const auto& name : registry.names()) {
    if (registry.isImplemented(name)) continue;
    try {
      registry.create(name, nlohmann::json::object());
      ADD_FAILURE() << name << " was created";
    } catch (const StepNotImplemented& e) {
      EXPECT_EQ(std::string(e.what()), "step " + name + " is not implemented yet");
    }
    Progress quiet;
    const StepRun run = pipeline.runStep(name, empty, quiet);
    EXPECT_EQ(run.outcome.status, StepStatus::Failed);
    EXPECT_EQ(run.outcome.message, "step " + name + " is not implemented yet");
    EXPECT_EQ(run.command, nullptr);
  }
}

TEST(StepRegistryTest, StepListsAreCheckedAndPutInCanonicalOrder) {
  const StepRegistry registry = StepRegistry::standard();
  EXPECT_EQ(registry.parseStepList("plan,odometry"), (std::vector<std::string>{"odometry", "plan"}));
  EXPECT_EQ(registry.parseStepList(" loops , refine"), (std::vector<std::string>{"loops", "refine"}));
  try {
    registry.parseStepList("odometry,bogus");
    ADD_FAILURE() << "bogus accepted";
  } catch (const UnknownStepError& e) {
    EXPECT_EQ(std::string(e.what()),
              "unknown step 'bogus'; valid steps: odometry, loops, posegraph, refine, flatten, plan");
  }
  EXPECT_THROW(registry.parseStepList("odometry,,plan"), UnknownStepError);
  EXPECT_THROW(registry.parseStepList("plan,plan"), UnknownStepError);
  EXPECT_THROW(registry.parseStepList(""), UnknownStepError);
}

TEST(StepRegistryTest, ImplementingAStepIsOneCallAndUnknownNamesAreRefused) {
  for (const auto& name : canonicalStepNames()) {
    EXPECT_TRUE(StepRegistry::standard().isImplemented(name)) << name;
  }
  StepRegistry registry(canonicalStepNames());  // names only, nothing implemented
  EXPECT_FALSE(registry.isImplemented("loops"));
  EXPECT_THROW(registry.create("loops", {}), StepNotImplemented);
  registry.implement("loops", [](const nlohmann::json& o) { return std::make_unique<ShiftStep>("loops", o); });
  EXPECT_TRUE(registry.isImplemented("loops"));
  EXPECT_EQ(registry.create("loops", {{"dx", 2.0}})->options()["dx"], 2.0);
  EXPECT_THROW(registry.implement("odometr", {}), UnknownStepError);
  EXPECT_THROW(registry.add("plan"), UnknownStepError);
}

TEST_F(PipelineOnDisk, SavesAfterEachGoodStepAndStopsAtTheFailure) {
  const Pipeline pipeline(fakeRegistry(&slow_units), {});
  RecordingProgress progress(folder);
  const PipelineResult result = pipeline.run(session, stack, {"first", "second", "broken", "slow"}, progress);

  ASSERT_EQ(result.steps.size(), 4u);
  EXPECT_EQ(result.steps[0].status, StepStatus::Succeeded);
  EXPECT_EQ(result.steps[1].status, StepStatus::Succeeded);
  EXPECT_EQ(result.steps[2].status, StepStatus::Failed);
  EXPECT_EQ(result.steps[2].message, "fake failure");
  EXPECT_EQ(result.steps[3].status, StepStatus::Skipped);
  EXPECT_EQ(result.steps[3].message, "not run: step broken failed");
  EXPECT_FALSE(result.ok());
  ASSERT_NE(result.firstProblem(), nullptr);
  EXPECT_EQ(result.firstProblem()->name, "broken");
  EXPECT_EQ(slow_units, 0);
  EXPECT_EQ(result.steps[0].summary.text, "shifted 3 scans");
  EXPECT_EQ(result.steps[0].summary.figures["scans"], 3);
  EXPECT_EQ(result.steps[0].options["dx"], 1.0);

  // On disk when each step started: nothing, then the first step's result, then both.
  ASSERT_EQ(progress.on_disk_at_start.size(), 3u);
  EXPECT_FALSE(progress.on_disk_at_start[0].scans[1].odometry.has_value());
  EXPECT_NEAR(odometryX(progress.on_disk_at_start[1], 1), 1.0 + 1.0, 1e-12);
  EXPECT_NEAR(odometryX(progress.on_disk_at_start[2], 1), 1.0 + 2.0, 1e-12);
  EXPECT_EQ(progress.finished, (std::vector<std::string>{"first ok", "second ok", "broken failed"}));
  EXPECT_EQ(progress.started.front(), "first 0/4");

  // After the failure: memory and disk are as after the second step.
  const Session on_disk = session::loadSession(folder);
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_NEAR(odometryX(session, k), static_cast<double>(k) + 2.0, 1e-12);
    EXPECT_NEAR(odometryX(on_disk, k), static_cast<double>(k) + 2.0, 1e-12);
  }
  EXPECT_TRUE(stack.isClean());

  // One undo per step.
  EXPECT_EQ(stack.position(), 2u);
  EXPECT_EQ(stack.undoLabel(), "second");
  stack.undo(session);
  EXPECT_NEAR(odometryX(session, 2), 2.0 + 1.0, 1e-12);
  EXPECT_EQ(stack.undoLabel(), "first");
  stack.undo(session);
  EXPECT_FALSE(session.scans[2].odometry.has_value());
  EXPECT_FALSE(stack.canUndo());
}

TEST_F(PipelineOnDisk, CancelPartwayKeepsTheSessionAsAfterTheLastGoodStep) {
  const Pipeline pipeline(fakeRegistry(&slow_units), {});
  // "first" reports 3 times (one per scan); cancel 3 reports into "slow".
  RecordingProgress progress(folder, 6);
  const PipelineResult result = pipeline.run(session, stack, {"first", "slow", "second"}, progress);

  ASSERT_EQ(result.steps.size(), 3u);
  EXPECT_EQ(result.steps[0].status, StepStatus::Succeeded);
  EXPECT_EQ(result.steps[1].status, StepStatus::Cancelled);
  EXPECT_EQ(result.steps[2].status, StepStatus::Skipped);
  EXPECT_EQ(slow_units, 3);  // stopped partway, not run to the end
  EXPECT_EQ(result.firstProblem()->name, "slow");

  const Session on_disk = session::loadSession(folder);
  EXPECT_TRUE(session.plan.empty());
  EXPECT_TRUE(on_disk.plan.empty());
  EXPECT_NEAR(odometryX(on_disk, 1), 2.0, 1e-12);
  EXPECT_NEAR(odometryX(session, 1), 2.0, 1e-12);
  EXPECT_EQ(stack.position(), 1u);
}

TEST_F(PipelineOnDisk, CancelBeforeTheFirstStepChangesNothing) {
  const Pipeline pipeline(fakeRegistry(&slow_units), {});
  const std::string before = fileText(folder / session::kSessionFileName);
  RecordingProgress progress(folder, 0);
  const PipelineResult result = pipeline.run(session, stack, {"first", "second"}, progress);
  EXPECT_EQ(result.steps[0].status, StepStatus::Cancelled);
  EXPECT_EQ(result.steps[1].status, StepStatus::Skipped);
  EXPECT_TRUE(progress.started.empty());
  EXPECT_EQ(stack.position(), 0u);
  EXPECT_EQ(fileText(folder / session::kSessionFileName), before);
}

TEST_F(PipelineOnDisk, AStepThatCannotBeBuiltFailsTheRunBeforeAnyWork) {
  StepRegistry registry = fakeRegistry(&slow_units);
  registry.add("missing");
  const std::string before = fileText(folder / session::kSessionFileName);
  {
    const Pipeline pipeline(registry, {});
    RecordingProgress progress(folder);
    const PipelineResult result = pipeline.run(session, stack, {"first", "missing"}, progress);
    EXPECT_EQ(result.steps[0].status, StepStatus::Skipped);
    EXPECT_EQ(result.steps[1].status, StepStatus::Failed);
    EXPECT_EQ(result.steps[1].message, "step missing is not implemented yet");
    EXPECT_TRUE(progress.started.empty());
  }
  {
    PipelineOptions options;
    options.config = {{"second", {{"dx", "ten"}}}};
    const Pipeline pipeline(registry, options);
    RecordingProgress progress(folder);
    const PipelineResult result = pipeline.run(session, stack, {"first", "second"}, progress);
    EXPECT_EQ(result.steps[0].status, StepStatus::Skipped);
    EXPECT_EQ(result.steps[1].status, StepStatus::Failed);
    EXPECT_EQ(result.steps[1].message, "invalid options for step second: dx must be a number");
  }
  EXPECT_EQ(stack.position(), 0u);
  EXPECT_EQ(fileText(folder / session::kSessionFileName), before);
}

TEST_F(PipelineOnDisk, ConfigIsMergedOverTheSessionSettings) {
  session.settings["first"] = {{"dx", 2.0}, {"keep", 1}};
  PipelineOptions options;
  options.config = {{"first", {{"dx", 5.0}}}};
  const Pipeline pipeline(fakeRegistry(&slow_units), options);
  EXPECT_EQ(pipeline.optionsFor("first", session), (nlohmann::json{{"dx", 5.0}, {"keep", 1}}));
  EXPECT_EQ(pipeline.optionsFor("second", session), nlohmann::json::object());
  Progress quiet;
  const PipelineResult result = pipeline.run(session, stack, {"first"}, quiet);
  ASSERT_TRUE(result.ok());
  EXPECT_NEAR(odometryX(session, 0), 5.0, 1e-12);

  session.settings["second"] = 3;  // not an object
  EXPECT_THROW(pipeline.optionsFor("second", session), std::invalid_argument);
}

TEST(PipelineOptionsTest, ConfigMustNameKnownStepsWithObjects) {
  const StepRegistry registry = StepRegistry::standard();
  PipelineOptions options;
  EXPECT_EQ(options.validate(registry), "");
  options.config = {{"odometry", {{"voxel", 0.5}}}};
  EXPECT_EQ(options.validate(registry), "");
  options.config = {{"odometri", nlohmann::json::object()}};
  EXPECT_EQ(options.validate(registry),
            "the configuration names an unknown step 'odometri'; valid steps: odometry, loops, posegraph, "
            "refine, flatten, plan");
  options.config = {{"loops", 3}};
  EXPECT_EQ(options.validate(registry), "the configuration of step loops must be a JSON object");
  options.config = nlohmann::json::array();
  EXPECT_NE(options.validate(registry), "");
  EXPECT_THROW(Pipeline(registry, options), std::invalid_argument);
}

TEST_F(PipelineOnDisk, AFailedSaveUndoesTheStep) {
  const Pipeline pipeline(fakeRegistry(&slow_units), {});
  session.folder = folder / "no_such_folder";  // saveSession needs an existing folder
  Progress quiet;
  const PipelineResult result = pipeline.run(session, stack, {"first", "second"}, quiet);
  EXPECT_EQ(result.steps[0].status, StepStatus::Failed);
  EXPECT_NE(result.steps[0].message.find("saving the session after step first failed"), std::string::npos);
  EXPECT_EQ(result.steps[1].status, StepStatus::Skipped);
  EXPECT_FALSE(session.scans[0].odometry.has_value());
  EXPECT_FALSE(stack.canUndo());
}

TEST_F(PipelineOnDisk, RunStepLeavesTheSessionAloneAndItsCommandIsOneUndo) {
  const Pipeline pipeline(fakeRegistry(&slow_units), {});
  const Session snapshot = session;
  Progress quiet;
  StepRun run = pipeline.runStep("first", snapshot, quiet);
  ASSERT_EQ(run.outcome.status, StepStatus::Succeeded);
  ASSERT_NE(run.command, nullptr);
  EXPECT_FALSE(session.scans[0].odometry.has_value());
  stack.push(session, std::move(run.command));
  EXPECT_NEAR(odometryX(session, 0), 1.0, 1e-12);
  stack.undo(session);
  EXPECT_FALSE(session.scans[0].odometry.has_value());
}

TEST_F(PipelineOnDisk, ReportAndTableSayWhatHappened) {
  const Pipeline pipeline(fakeRegistry(&slow_units), {});
  Progress quiet;
  const PipelineResult result = pipeline.run(session, stack, {"first", "broken", "second"}, quiet);
  const nlohmann::json report = reportJson(result);
  EXPECT_EQ(report["ok"], false);
  ASSERT_EQ(report["steps"].size(), 3u);
  EXPECT_EQ(report["steps"][0]["name"], "first");
  EXPECT_EQ(report["steps"][0]["status"], "ok");
  EXPECT_EQ(report["steps"][0]["figures"]["scans"], 3);
  EXPECT_EQ(report["steps"][0]["timings"][0]["phase"], "shift");
  EXPECT_GE(report["steps"][0]["seconds"].get<double>(), 0.0);
  EXPECT_EQ(report["steps"][1]["status"], "failed");
  EXPECT_EQ(report["steps"][1]["message"], "fake failure");
  EXPECT_EQ(report["steps"][2]["status"], "skipped");

  const std::string table = summaryTable(result);
  EXPECT_NE(table.find("step"), std::string::npos);
  EXPECT_NE(table.find("shifted 3 scans"), std::string::npos);
  EXPECT_NE(table.find("fake failure"), std::string::npos);
  EXPECT_NE(table.find("not run: step broken failed"), std::string::npos);
  EXPECT_NE(table.find("total"), std::string::npos);
  EXPECT_NE(table.find("1 ok, 1 failed, 1 skipped"), std::string::npos);
}

}  // namespace
}  // namespace mapstation::pipeline
