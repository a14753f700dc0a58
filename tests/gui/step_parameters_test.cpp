// Step parameters as widgets and the last run as a table (#18), driven through the headless GUI:
// a widget edited (typed after Ctrl+click, typed into a field), Apply, the session's settings and
// the undo label; a typed value out of range clamped; reset to the default; the JSON under
// "advanced" kept in sync; the table of a finished flatten run; one Open / Save as set.
#include <gtest/gtest.h>
#include <imgui.h>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <string>

#include "gui_test_driver.hpp"
#include "gui_test_session.hpp"
#include "mapstation/gui/run_summary_table.hpp"
#include "mapstation/geometry/occupancy_grid.hpp"
#include "mapstation/io/grid_map_io.hpp"
#include "test_data.hpp"

namespace mapstation::gui {
namespace {

struct Driver : test::GuiTestDriver {
  Driver() : GuiTestDriver(test::guiTestPipeline(), test::ClickScroll::IntoPanel) {}

  // Drawn in a fresh frame (hit boxes stay from earlier frames otherwise).
  bool drawnNow(const std::string& widget) {
    app->state().hit_boxes.erase(widget);
    frame();
    return has(widget);
  }
  // Inside the area's box less `margin` (a scrolling box clips within its padding).
  bool inside(const std::string& widget, const std::string& area, float margin = 0.f) const {
    if (!has(widget) || !has(area)) return false;
    const auto w = box(widget), a = box(area);
    return w[1] >= a[1] + margin && w[3] <= a[3] - margin && w[0] >= a[0] && w[2] <= a[2];
  }
  // The main panel scrolled to the step's widgets, then the widgets' box scrolled (the wheel
  // over it) until the option's row lies inside it.
  void scrollToOption(const std::string& step, const std::string& option) {
    const std::string row = step + "/option/" + option, area = step + "/options";
    scrollTo(area);
    ImGuiIO& io = ImGui::GetIO();
    for (int i = 0; i < 60 && !inside(row, area, 8.f); ++i) {
      const auto r = box(row), a = box(area);
      io.MousePos = centre(area);
      io.MouseWheel = r[1] < a[1] ? 0.5f : -0.5f;
      frame();
      io.MouseWheel = 0.f;
      frame();
    }
    ASSERT_TRUE(inside(row, area, 8.f)) << row << " not shown inside " << area;
  }
  // Ctrl+click on a slider opens its text field; `text` typed over its value, then Enter.
  void ctrlClickAndType(const std::string& widget, const std::string& text) {
    ImGuiIO& io = ImGui::GetIO();
    io.MousePos = centre(widget);
    frame();
    io.KeyCtrl = true;
    io.MouseDown[0] = true;
    frame();
    io.MouseDown[0] = false;
    frame();
    io.KeyCtrl = false;
    frame();
    ASSERT_TRUE(io.WantTextInput) << "Ctrl+click did not open the text field of " << widget;
    for (const char ch : text) {
      io.AddInputCharacter(static_cast<unsigned>(ch));
      frame();
    }
    io.KeysDown[GLFW_KEY_ENTER] = true;
    frame();
    io.KeysDown[GLFW_KEY_ENTER] = false;
    frames(2);
  }
  nlohmann::json settings(const std::string& step) const {
    const auto& all = app->session().settings;
    const auto it = all.find(step);
    return it == all.end() ? nlohmann::json::object() : *it;
  }
};

std::filesystem::path session(const std::string& name) {
  const auto dir = test::freshTempDir(name);
  test::makeGuiTestSession(dir, 4, 1);
  return dir;
}

TEST(StepParameters, AWidgetEditedAndAppliedIsOneUndoableSettingsChangeAndTypedValuesAreClamped) {
  Driver d;
  ASSERT_TRUE(d.app->openSession(session("step_parameters_edit")));
  d.waitForClouds();
  ASSERT_TRUE(d.openSection("flatten"));
  // The widgets are the editor, open in the section; the JSON is folded away.
  ASSERT_TRUE(d.has("flatten/option/resolution"));
  EXPECT_TRUE(d.inside("flatten/option/resolution", "flatten/options"));
  EXPECT_TRUE(d.has("flatten/advanced"));
  EXPECT_FALSE(d.has("flatten/json"));
  EXPECT_FALSE(d.drawnNow("flatten/pending"));
  const nlohmann::json before = d.settings("flatten");
  ASSERT_FALSE(before.contains("max_floor_slope_deg")) << before.dump();

  // A slider (0..80 deg) typed into after Ctrl+click: 30 is taken, 150 ends at 80.
  d.scrollToOption("flatten", "max_floor_slope_deg");
  d.ctrlClickAndType("flatten/option/max_floor_slope_deg", "30");
  auto text = nlohmann::json::parse(d.app->state().options_text["flatten"]);
  EXPECT_DOUBLE_EQ(text.value("max_floor_slope_deg", -1.0), 30.0) << text.dump();
  EXPECT_TRUE(d.drawnNow("flatten/pending"));  // "not applied" beside Apply
  d.ctrlClickAndType("flatten/option/max_floor_slope_deg", "150");
  text = nlohmann::json::parse(d.app->state().options_text["flatten"]);
  EXPECT_DOUBLE_EQ(text.value("max_floor_slope_deg", -1.0), 80.0) << text.dump();
  // A field with a lower bound only (min_floor_points >= 1): -5 typed ends at 1.
  d.scrollToOption("flatten", "min_floor_points");
  test::typeInto(d, "flatten/option/min_floor_points", "-5", /*enter=*/true);
  text = nlohmann::json::parse(d.app->state().options_text["flatten"]);
  EXPECT_EQ(text.value("min_floor_points", -1), 1) << text.dump();
  // Nothing reached the session yet.
  EXPECT_EQ(d.settings("flatten"), before);
  EXPECT_FALSE(d.app->stack().canUndo());

  ASSERT_TRUE(d.click("flatten/apply"));
  d.frames(2);
  const nlohmann::json after = d.settings("flatten");
  EXPECT_DOUBLE_EQ(after.value("max_floor_slope_deg", -1.0), 80.0) << after.dump();
  EXPECT_EQ(after.value("min_floor_points", -1), 1) << after.dump();
  ASSERT_TRUE(d.app->stack().canUndo());
  EXPECT_EQ(d.app->stack().undoLabel(), "parameters of flatten");
  EXPECT_EQ(d.app->stack().size(), 1u);
  EXPECT_FALSE(d.drawnNow("flatten/pending"));

  // Apply again with nothing changed: no second edit.
  d.click("flatten/apply");
  d.frames(2);
  EXPECT_EQ(d.app->stack().size(), 1u);

  // Undo: the settings go back, and the widgets' text follows them (it showed the applied ones).
  ASSERT_TRUE(d.click("session/undo"));
  d.frames(2);
  EXPECT_EQ(d.settings("flatten"), before);
  EXPECT_EQ(nlohmann::json::parse(d.app->state().options_text["flatten"]), before);
}

TEST(StepParameters, ResetGoesBackToTheDefaultAndTheAdvancedJsonShowsTheWidgetsEdits) {
  Driver d;
  ASSERT_TRUE(d.app->openSession(session("step_parameters_reset")));
  d.waitForClouds();
  ASSERT_TRUE(d.openSection("flatten"));
  d.scrollToOption("flatten", "min_floor_points");
  test::typeInto(d, "flatten/option/min_floor_points", "7", /*enter=*/true);
  ASSERT_EQ(nlohmann::json::parse(d.app->state().options_text["flatten"]).value("min_floor_points", -1), 7);
  // The default, from the step's option table.
  const auto specs = pipeline::StepRegistry::standard().optionSpecs("flatten");
  const auto spec = std::find_if(specs.begin(), specs.end(), [](const auto& s) { return s.name == "min_floor_points"; });
  ASSERT_NE(spec, specs.end());
  ASSERT_NE(spec->default_value, 7);
  d.scrollToOption("flatten", "min_floor_points");
  ASSERT_TRUE(d.has("flatten/option/min_floor_points/reset"));
  d.clickAt(d.centre("flatten/option/min_floor_points/reset"));
  d.frames(1);
  EXPECT_EQ(nlohmann::json::parse(d.app->state().options_text["flatten"]).value("min_floor_points", -1), spec->default_value);

  // The JSON under "advanced": opened, edited there, and the widgets take it.
  ASSERT_TRUE(d.click("flatten/advanced"));
  d.frames(1);
  ASSERT_TRUE(d.has("flatten/json"));
  test::typeInto(d, "flatten/json", "{\"min_floor_points\": 9}");
  d.frames(1);
  EXPECT_EQ(nlohmann::json::parse(d.app->state().options_text["flatten"]).value("min_floor_points", -1), 9);
  ASSERT_TRUE(d.click("flatten/apply"));
  d.frames(2);
  EXPECT_EQ(d.settings("flatten").value("min_floor_points", -1), 9);
  // Revert after an unapplied edit: back to the session's.
  d.scrollToOption("flatten", "min_floor_points");
  d.clickAt(d.centre("flatten/option/min_floor_points/reset"));
  EXPECT_TRUE(d.drawnNow("flatten/pending"));
  ASSERT_TRUE(d.click("flatten/revert"));
  EXPECT_FALSE(d.drawnNow("flatten/pending"));
  EXPECT_EQ(nlohmann::json::parse(d.app->state().options_text["flatten"]).value("min_floor_points", -1), 9);
}

TEST(StepParameters, TheLastRunIsATableOfFiguresWithUnits) {
  Driver d;
  ASSERT_TRUE(d.app->openSession(session("step_parameters_summary")));
  d.waitForClouds();
  ASSERT_TRUE(d.openSection("flatten"));
  ASSERT_TRUE(d.click("flatten/run"));
  d.waitForJob();
  d.frames(2);
  ASSERT_FALSE(d.app->session().grid_map.empty()) << "flatten did not finish";
  const auto& figures = d.app->state().last_figures["flatten"];
  ASSERT_TRUE(figures.is_object() && figures.contains("width")) << figures.dump();
  d.scrollTo("flatten/summary");
  ASSERT_TRUE(d.has("flatten/summary"));
  const auto table = d.box("flatten/summary");
  const auto rows = summaryRows(figures);
  ASSERT_GE(rows.size(), 10u);
  // The rows as drawn: inside the table, one under the other, the visible ones at least.
  float last_top = table[1];
  int visible = 0;
  for (const SummaryRow& row : rows) {
    ASSERT_TRUE(d.has("flatten/summary/" + row.key)) << row.key;
    const auto b = d.box("flatten/summary/" + row.key);
    EXPECT_GT(b[1], last_top) << row.key;
    last_top = b[1];
    if (b[3] <= table[3]) {
      ++visible;
      EXPECT_GE(b[0], table[0]);
      EXPECT_LE(b[2], table[2]);
      EXPECT_GT(b[2] - b[0], 200.f) << row.key << ": the row spans name, value and unit";
    }
  }
  EXPECT_GE(visible, 8);
  // What the rows say: the grid's figures, units from the names, numbers to four digits.
  auto find = [&rows](const std::string& key) {
    const auto it = std::find_if(rows.begin(), rows.end(), [&key](const SummaryRow& r) { return r.key == key; });
    return it == rows.end() ? SummaryRow{} : *it;
  };
  EXPECT_EQ(find("width").value, std::to_string(figures["width"].get<long long>()));
  EXPECT_EQ(find("free_area_m2").name, "free_area");
  EXPECT_EQ(find("free_area_m2").unit, "m2");
  EXPECT_EQ(find("free_area_m2").value, formatFigure(figures["free_area_m2"].get<double>()));
  EXPECT_EQ(find("resolution").value, formatFigure(figures["resolution"].get<double>()));
  EXPECT_EQ(find("seconds").unit, "s");
}

// Every row of `figures` drawn in the table of `step`'s panel, with the value the table formats.
void expectTableOf(Driver& d, const std::string& step, const nlohmann::json& figures) {
  d.scrollTo(step + "/summary");
  ASSERT_TRUE(d.drawnNow(step + "/summary")) << step;
  const auto rows = summaryRows(figures);
  ASSERT_GE(rows.size(), 5u) << figures.dump();
  for (const SummaryRow& row : rows) EXPECT_TRUE(d.has(step + "/summary/" + row.key)) << step << ": " << row.key;
  const auto table = d.box(step + "/summary"), first = d.box(step + "/summary/" + rows.front().key);
  EXPECT_GE(first[1], table[1]);
  EXPECT_GT(first[2] - first[0], 200.f) << "the row spans name, value and unit";
}

TEST(StepParameters, PoseGraphAndPlanPanelsShowTheLastRunAsATableToo) {
  // Five scans with odometry wandering sideways (the solver has work) in an 8 x 5 m room (the
  // plan has a grid), and a quick plan setting.
  const auto dir = test::freshTempDir("step_parameters_summary_pg_plan");
  test::makeGuiTestSession(dir, 5, 0, [&dir](session::Session& s) {
    for (auto& scan : s.scans) scan.odometry->translation().y() = scan.id % 2 ? 0.8 : 0.0;
    s.settings["posegraph"] = {{"init", "poses"}};
    test::addRoomGridAndQuickPlan(dir, s);
  });
  Driver d;
  ASSERT_TRUE(d.app->openSession(dir));
  d.waitForClouds();
  ASSERT_TRUE(d.openSection("posegraph"));
  ASSERT_FALSE(d.has("posegraph/summary")) << "no table before a run";
  ASSERT_TRUE(d.click("posegraph/run"));
  d.waitForJob();
  d.frames(2);
  const auto& pg = d.app->state().last_figures["posegraph"];
  ASSERT_TRUE(pg.is_object() && pg.contains("final_chi2")) << pg.dump();
  expectTableOf(d, "posegraph", pg);

  ASSERT_TRUE(d.openSection("plan"));
  ASSERT_TRUE(d.click("plan/run"));
  d.waitForJob();
  d.frames(2);
  ASSERT_FALSE(d.app->session().plan.empty());
  const auto& plan = d.app->state().last_figures["plan"];
  ASSERT_TRUE(plan.is_object() && plan.contains("coverage_time_s")) << plan.dump();
  expectTableOf(d, "plan", plan);
}

TEST(RunSummaryTable, RowsFlattenObjectsSummariseArraysAndFormatNumbers) {
  const nlohmann::json figures = {
      {"iterations", 12},
      {"final_cost", 0.000162164},
      {"mean_translation_change_m", 0.0312345},
      {"max_rotation_change_deg", 1.23456},
      {"points", 12345678},
      {"area_m2", 12345.67},
      {"converged", true},
      {"termination", "function tolerance"},
      {"bias", {0.1, -0.2, 0.3}},
      {"cost", {5.0, 4.0, 3.5, 3.4, 3.39}},
      {"warnings", nlohmann::json::array()},
      {"kept_proposed_reasons", {{"low_fitness", 3}, {"over_cap", {{"near", 1}}}}},
      {"grid", std::string(80, 'g')},
  };
  const auto rows = summaryRows(figures);
  std::map<std::string, SummaryRow> by_key;
  for (const auto& r : rows) by_key[r.key] = r;
  EXPECT_EQ(by_key["iterations"].value, "12");
  EXPECT_EQ(by_key["final_cost"].value, "1.622e-04");
  EXPECT_EQ(by_key["mean_translation_change_m"].value, "0.03123");
  EXPECT_EQ(by_key["mean_translation_change_m"].unit, "m");
  EXPECT_EQ(by_key["mean_translation_change_m"].name, "mean_translation_change");
  EXPECT_EQ(by_key["max_rotation_change_deg"].value, "1.235");
  EXPECT_EQ(by_key["max_rotation_change_deg"].unit, "deg");
  EXPECT_EQ(by_key["points"].value, "12345678");
  EXPECT_EQ(by_key["area_m2"].value, "12346");
  EXPECT_EQ(by_key["converged"].value, "yes");
  EXPECT_EQ(by_key["termination"].value, "function tolerance");
  EXPECT_EQ(by_key["bias"].value, "0.1, -0.2, 0.3");
  EXPECT_TRUE(by_key["bias"].series.empty());
  EXPECT_EQ(by_key["cost"].value, "5 values, 3.39..5");
  EXPECT_EQ(by_key["cost"].series.size(), 5u);
  EXPECT_EQ(by_key["warnings"].value, "none");
  EXPECT_EQ(by_key["kept_proposed_reasons.low_fitness"].value, "3");
  EXPECT_EQ(by_key["kept_proposed_reasons.over_cap.near"].value, "1");
  EXPECT_EQ(by_key.count("kept_proposed_reasons"), 0u);
  EXPECT_EQ(by_key["grid"].value.size(), 48u);
  EXPECT_EQ(by_key["grid"].detail, std::string(80, 'g'));
  EXPECT_EQ(rows.size(), 14u);
  EXPECT_EQ(formatFigure(3.14159), "3.142");
  EXPECT_EQ(formatFigure(0.0), "0");
  EXPECT_EQ(formatFigure(-2.5e10), "-2.500e+10");
  EXPECT_EQ(splitUnit("seconds").second, "s");
  EXPECT_EQ(splitUnit("elapsed_ms").second, "ms");
  EXPECT_EQ(splitUnit("scans").second, "");
  EXPECT_TRUE(summaryRows(nlohmann::json::array()).empty());
}

TEST(SessionPanel, OneOpenAndOneSaveAsThroughTheFileDialog) {
  Driver d;
  const auto dir = session("step_parameters_session_buttons");
  ASSERT_TRUE(d.app->openSession(dir));
  d.waitForClouds();
  EXPECT_TRUE(d.has("session/open_dialog"));
  EXPECT_TRUE(d.has("session/save_as_dialog"));
  EXPECT_TRUE(d.has("session/save"));
  EXPECT_FALSE(d.has("session/open"));  // the button without the dialog is gone
  // The three on one line.
  EXPECT_FLOAT_EQ(d.box("session/open_dialog")[1], d.box("session/save_as_dialog")[1]);
  EXPECT_FLOAT_EQ(d.box("session/open_dialog")[1], d.box("session/save")[1]);
  ASSERT_TRUE(d.click("session/open_dialog"));
  EXPECT_TRUE(d.app->state().file_dialog.open);
  EXPECT_EQ(d.app->state().file_dialog.purpose, "open");
}

// Not a check: the picture for screenshots/ on a real session. MAPSTATION_STEP_PARAMETERS_DEMO=<a
// copy of demo-out/garage> (flatten writes its grid there) and MAPSTATION_STEP_PARAMETERS_SHOT=out.png.
TEST(StepParameters, DemoScreenshot) {
  const char* demo = std::getenv("MAPSTATION_STEP_PARAMETERS_DEMO");
  const char* out = std::getenv("MAPSTATION_STEP_PARAMETERS_SHOT");
  if (!demo || !out) GTEST_SKIP() << "set MAPSTATION_STEP_PARAMETERS_DEMO and MAPSTATION_STEP_PARAMETERS_SHOT";
  Driver d;
  ASSERT_TRUE(d.app->openSession(demo));
  d.waitForClouds(600.0);
  ASSERT_TRUE(d.openSection("flatten"));
  ASSERT_TRUE(d.click("flatten/run"));
  d.waitForJob(600.0);
  d.frames(2);
  ASSERT_TRUE(d.app->state().last_figures.count("flatten"));
  d.scrollToOption("flatten", "max_floor_slope_deg");
  d.ctrlClickAndType("flatten/option/max_floor_slope_deg", "25");  // edited, not applied yet
  d.app->state().view = View::Grid;
  d.app->state().request_frame = true;
  d.scrollTo("flatten/summary");
  d.frames(3);
  ImGui::GetIO().MousePos = d.centre("flatten/option/max_floor_slope_deg/name");  // its tooltip
  d.frames(3);
  d.captureWindow(out);
  EXPECT_TRUE(std::filesystem::exists(out));
}

}  // namespace
}  // namespace mapstation::gui
