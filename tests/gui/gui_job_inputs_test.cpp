// A running job is refused only when something it read changed (#18): a grid stroke during a
// refine keeps both, while flatten and plan (which read or replace the grid) lock the grid
// editor until they end, and the panel says why. Driven through the GUI test driver.
#include <gtest/gtest.h>
#include <imgui.h>

#include <chrono>
#include <thread>

#include "gui_test_driver.hpp"
#include "map_editor_test_driver.hpp"  // makeSessionWithGrid
#include "mapstation/gui/step_inputs.hpp"

namespace mapstation::gui {
namespace {

using geometry::Occupancy;

// A job for the guard to judge, under the name of a real step (so its inputs are that step's):
// reports `units` times `unit_ms` apart, then moves every odometry pose `dz` up (one patch).
class SlowStep : public pipeline::Step {
 public:
  SlowStep(std::string name, double dz) : name_(std::move(name)), dz_(dz) {}
  std::string name() const override { return name_; }
  nlohmann::json options() const override { return nlohmann::json::object(); }
  pipeline::StepResult run(const session::Session& snapshot, pipeline::Progress& progress) override {
    for (int i = 0; i < 80; ++i) {
      pipeline::throwIfCancelled(progress);
      progress.report(i / 80.0, "unit " + std::to_string(i));
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    session::SessionPatch patch;
    for (const auto& scan : snapshot.scans) {
      if (!scan.odometry) continue;
      session::Pose3 p = *scan.odometry;
      p.translation().z() += dz_;
      patch.poses[session::PoseSet::Odometry][scan.id] = p;
    }
    pipeline::StepResult result;
    result.command = session::makePatchCommand(name_, std::move(patch));
    result.summary.text = "slow " + name_;
    return result;
  }

 private:
  std::string name_;
  double dz_;
};

pipeline::Pipeline slowPipeline() {
  auto registry = pipeline::StepRegistry::standard();
  for (const std::string step : {"refine", "flatten", "plan"}) {
    registry.implement(step, [step](const nlohmann::json&) { return std::make_unique<SlowStep>(step, 1.0); });
  }
  return test::guiTestPipeline(std::move(registry));
}

// The grid editor's session (the map editor tests' driver), open in the grid view with the slow steps.
struct Driver : map_editor_test::Driver {
  Driver() : map_editor_test::Driver(slowPipeline(), test::ClickScroll::IntoPanel) {}
  double firstZ() { return app->session().scans[0].odometry->translation().z(); }
};

TEST(JobInputs, APaintStrokeDuringARefineKeepsTheStrokeAndTheRefine) {
  const auto dir = map_editor_test::makeSessionWithGrid("job_inputs_refine");
  Driver d;
  d.open(dir);
  const double z0 = d.firstZ();
  ASSERT_EQ(d.cellAt(6.0, 2.0), Occupancy::Free);
  d.app->state().editor.tool = GridTool::Obstacle;
  ASSERT_EQ(d.app->jobs().start("refine", d.app->session()), "");
  d.frames(1);
  EXPECT_TRUE(d.app->state().editor.locked.empty()) << "refine does not read the grid";
  d.stroke({{5.0, 2.0}, {7.0, 2.0}});
  ASSERT_TRUE(d.app->jobs().running()) << "the stroke ended after the job: the test proves nothing";
  EXPECT_EQ(d.cellAt(6.0, 2.0), Occupancy::Occupied);
  d.waitForJob();
  // Both kept: the stroke's cells and the refine's poses, two undo steps.
  EXPECT_EQ(d.cellAt(6.0, 2.0), Occupancy::Occupied);
  EXPECT_NEAR(d.firstZ(), z0 + 1.0, 1e-12) << d.app->state().last_summary["refine"];
  EXPECT_EQ(d.app->stack().undoLabel(), "refine");
  EXPECT_EQ(d.app->stack().size(), 2u);
  for (const auto& line : d.app->state().log) EXPECT_EQ(line.text.find("was not applied"), std::string::npos) << line.text;
}

// While flatten or plan runs the tools are disabled and a stroke paints nothing; the panel says
// why; after the job the chosen tool paints again.
TEST(JobInputs, WhileAGridJobRunsTheGridEditorIsLockedAndSaysWhy) {
  for (const std::string step : {"plan", "flatten"}) {
    SCOPED_TRACE(step);
    const auto dir = map_editor_test::makeSessionWithGrid("job_inputs_lock_" + step);
    Driver d;
    d.open(dir);
    d.app->state().editor.tool = GridTool::Obstacle;
    ASSERT_TRUE(d.openSection("flatten"));  // the grid editor lives in the flatten section
    ASSERT_EQ(d.app->jobs().start(step, d.app->session()), "");
    d.frames(2);
    const std::string locked = d.app->state().editor.locked;
    EXPECT_NE(locked.find(step + " is running"), std::string::npos) << locked;
    EXPECT_NE(locked.find("grid"), std::string::npos) << locked;
    EXPECT_TRUE(d.has("editor/locked")) << "the panel shows why";
    // A stroke and a click on another tool: nothing happens.
    d.stroke({{5.0, 2.0}, {7.0, 2.0}});
    d.click("editor/tool/free");
    ASSERT_TRUE(d.app->jobs().running());
    EXPECT_EQ(d.cellAt(6.0, 2.0), Occupancy::Free);
    EXPECT_FALSE(d.app->stack().canUndo());
    EXPECT_EQ(d.app->state().editor.tool, GridTool::Obstacle) << "a disabled tool button took the click";
    d.waitForJob();
    EXPECT_EQ(d.app->stack().undoLabel(), step) << "its result was applied: " << d.app->state().last_summary[step];
    EXPECT_TRUE(d.app->state().editor.locked.empty());
    d.stroke({{5.0, 2.0}, {7.0, 2.0}});
    EXPECT_EQ(d.cellAt(6.0, 2.0), Occupancy::Occupied) << "after the job the tool paints";
  }
}

// The table behind the guard: what each step depends on.
TEST(JobInputs, EachStepDependsOnWhatItReadsOrReplaces) {
  EXPECT_FALSE(stepDependsOn("refine").grid);
  EXPECT_FALSE(stepDependsOn("posegraph").grid);
  EXPECT_FALSE(stepDependsOn("loops").grid);
  EXPECT_FALSE(stepDependsOn("refine").deletions);
  EXPECT_TRUE(stepDependsOn("refine").poses);
  EXPECT_TRUE(stepDependsOn("posegraph").loops);
  EXPECT_TRUE(stepDependsOn("flatten").grid);
  EXPECT_TRUE(stepDependsOn("flatten").deletions);
  EXPECT_TRUE(stepDependsOn("plan").grid);
  EXPECT_FALSE(stepDependsOn("plan").poses);
  EXPECT_TRUE(stepDependsOn("no such step").grid);
  session::Session s;
  s.settings = {{"refine", {{"a", 1}}}, {"plan", {{"b", 2}}}};
  const session::Revisions before = s.revisions;
  const nlohmann::json refine_settings = settingsRead("refine", s);
  ++s.revisions.grid;
  EXPECT_EQ(changedInputs("refine", before, refine_settings, s), "");
  EXPECT_EQ(changedInputs("plan", before, settingsRead("plan", s), s), "the grid");
  // Another step's parameters: no change for refine; its own: a change.
  s.settings["plan"]["b"] = 3;
  ++s.revisions.settings;
  EXPECT_EQ(changedInputs("refine", before, refine_settings, s), "");
  s.settings["refine"]["a"] = 5;
  ++s.revisions.poses;
  EXPECT_EQ(changedInputs("refine", before, refine_settings, s), "the poses and its parameters");
}

}  // namespace
}  // namespace mapstation::gui
