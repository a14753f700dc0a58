// The pipeline step "plan": plans on the session's grid (and its no-go mask; unsaved edits
// included), returns the plan CSV and report in one undoable command setting session.plan, which
// saveSession writes into the session folder.
#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>

#include "mapstation/io/grid_map_io.hpp"
#include "mapstation/mapping/nogo_mask.hpp"
#include "mapstation/session/grid_commands.hpp"
#include "mapstation/session/session_parts.hpp"
#include "mapstation/pipeline/pipeline.hpp"
#include "mapstation/pipeline/step_registry.hpp"
#include "mapstation/session/command.hpp"
#include "planning_test_maps.hpp"
#include "run_mapstation.hpp"
#include "steps/plan_step.hpp"
#include "test_data.hpp"

namespace mapstation::pipeline {
namespace {

using geometry::Occupancy;

session::Session sessionWithMap(const std::string& name) {
  const auto dir = mapstation::test::freshTempDir(name);
  auto g = planning::test::blankGrid(100, 80);
  planning::test::fillRect(g, 5, 5, 95, 75, Occupancy::Free);
  planning::test::fillRect(g, 40, 30, 60, 50, Occupancy::Occupied);
  io::writeGridMap(dir / "map.yaml", g);
  session::Session s;
  s.folder = dir;
  s.grid_map = "map.yaml";
  return s;
}

TEST(PlanStep, ReturnsAUniquePlanThatSavingWrites) {
  session::Session s = sessionWithMap("plan_step_unique");
  Progress progress;
  auto step = makePlanStep({{"radius", 0.25}, {"seed", 3}, {"budget", 5.0}});
  StepResult first = step->run(s, progress);
  ASSERT_TRUE(first.command);
  first.command->apply(s);
  EXPECT_EQ(s.plan, "plan.csv");
  EXPECT_FALSE(std::filesystem::exists(s.folder / "plan.csv"));  // run() writes nothing
  session::saveSession(s);
  EXPECT_TRUE(std::filesystem::exists(s.folder / "plan.csv"));
  EXPECT_TRUE(std::filesystem::exists(s.folder / "plan.json"));
  ASSERT_TRUE(s.plan_data);
  EXPECT_EQ(mapstation::test::readFileText(s.folder / "plan.csv"), s.plan_data->csv);
  EXPECT_EQ(first.summary.figures["collisions"], 0);
  EXPECT_GE(first.summary.figures["covered_fraction"].get<double>(), 0.99);
  EXPECT_GT(first.summary.figures["coverage_time_s"].get<double>(), 0.0);
  // A second run never overwrites the first plan; undo brings the first one back.
  StepResult second = step->run(s, progress);
  second.command->apply(s);
  EXPECT_EQ(s.plan, "plan-2.csv");
  second.command->revert(s);
  EXPECT_EQ(s.plan, "plan.csv");
}

TEST(PlanStep, RunsInThePipelineWithTheSessionsSettingsAndNoGoZones) {
  session::Session s = sessionWithMap("plan_step_pipeline");
  mapping::NoGoMask mask(100, 80);
  for (int y = 0; y < 80; ++y)
    for (int x = 70; x < 80; ++x) mask.nogo[static_cast<std::size_t>(y) * 100 + x] = 1;
  mapping::writeNoGoMaskFor(s.folder / "map.yaml", mask);
  s.settings["plan"] = {{"radius", 0.2}, {"start", {1.0, 1.0}}};
  PipelineOptions options;
  options.save_after_each_step = false;
  const Pipeline pipeline(StepRegistry::standard(), options);
  session::CommandStack stack;
  Progress progress;
  const PipelineResult result = pipeline.run(s, stack, {"plan"}, progress);
  ASSERT_TRUE(result.ok()) << (result.firstProblem() ? result.firstProblem()->message : "");
  EXPECT_DOUBLE_EQ(result.steps[0].options["radius"].get<double>(), 0.2);
  EXPECT_EQ(s.plan, "plan.csv");
  EXPECT_EQ(result.steps[0].summary.figures["nogo_cells"], 800);
  // The path stays left of the no-go band (x < 3.5 m) and starts at the start.
  ASSERT_TRUE(s.plan_data);
  const std::string csv = s.plan_data->csv;
  EXPECT_EQ(csv.rfind("x,y,t\n1.0000,1.0000,0.000\n", 0), 0u) << csv.substr(0, 60);
  std::istringstream lines(csv);
  std::string line;
  std::getline(lines, line);
  while (std::getline(lines, line)) EXPECT_LT(std::stod(line.substr(0, line.find(','))), 3.5 - 0.2) << line;
  ASSERT_TRUE(stack.canUndo());
  stack.undo(s);
  EXPECT_TRUE(s.plan.empty());
}

TEST(PlanStep, PlansOnTheUnsavedGridEdits) {
  session::Session s = sessionWithMap("plan_step_unsaved_edits");
  session::CommandStack stack;
  ASSERT_NE(session::loadGrid(s), nullptr);
  // A no-go band over the right part of the room, not saved: the plan must see it.
  mapping::GridDiff zone;
  zone.label = "no-go band";
  for (int y = 0; y < 80; ++y)
    for (int x = 70; x < 80; ++x) zone.mask.push_back({static_cast<std::uint32_t>(y * 100 + x), 0, 1});
  stack.push(s, session::makeGridEditCommand(s, std::move(zone)));
  Progress progress;
  StepResult r = makePlanStep({{"radius", 0.2}, {"start", {1.0, 1.0}}})->run(s, progress);
  EXPECT_EQ(r.summary.figures["nogo_cells"], 800);
  r.command->apply(s);
  std::istringstream lines(s.plan_data->csv);
  std::string line;
  std::getline(lines, line);
  while (std::getline(lines, line)) EXPECT_LT(std::stod(line.substr(0, line.find(','))), 3.5 - 0.2) << line;
  EXPECT_FALSE(std::filesystem::exists(mapping::noGoMaskPathFor(s.folder / "map.yaml")));  // still unsaved
}

TEST(PlanStep, TheBudgetOfOlderSessionsIsAcceptedButTheGenerationBudgetDecides) {
  // Sessions written before the generation budget hold "budget": 10 (seconds of tour search). It must
  // still load, and must not become a wall-clock cap that makes the plan depend on the machine.
  const planning::CoveragePlanOptions defaults;
  const planning::CoveragePlanOptions old = planOptionsFromJson({{"budget", 10.0}});
  EXPECT_EQ(old.time_limit_s, defaults.time_limit_s);
  EXPECT_EQ(old.tour_generations, defaults.tour_generations);
  EXPECT_EQ(planOptionsFromJson({{"time_limit", 7.5}}).time_limit_s, 7.5);
  EXPECT_THROW(planOptionsFromJson({{"budget", "long"}}), std::invalid_argument);
  EXPECT_FALSE(planOptionsToJson(old).contains("budget"));
}

TEST(PlanStep, BadOptionsAndInputsAreClearErrors) {
  try {
    makePlanStep({{"radius", "big"}});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("radius"), std::string::npos) << e.what();
  }
  try {
    makePlanStep({{"speed", 1.0}});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("speed"), std::string::npos) << e.what();
  }
  EXPECT_THROW(makePlanStep({{"start", {1.0}}}), std::invalid_argument);
  EXPECT_THROW(makePlanStep({{"seed", -1}}), std::invalid_argument);
  EXPECT_THROW(makePlanStep({{"generations", -1}}), std::invalid_argument);
  EXPECT_THROW(makePlanStep({{"time_limit", -1.0}}), std::invalid_argument);
  EXPECT_NO_THROW(makePlanStep({{"generations", 20}, {"time_limit", 0.0}}));
  EXPECT_THROW(makePlanStep({{"overlap", 2.0}}), std::invalid_argument);

  Progress progress;
  session::Session empty;
  empty.folder = mapstation::test::freshTempDir("plan_step_nomap");
  try {
    makePlanStep({})->run(empty, progress);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no grid map"), std::string::npos) << e.what();
  }
  session::Session s = sessionWithMap("plan_step_badstart");
  try {
    makePlanStep({{"start", {2.5, 2.0}}})->run(s, progress);  // inside the pillar
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("inside an obstacle"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("map.yaml"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace mapstation::pipeline
