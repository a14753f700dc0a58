// The Pose graph and Plan panels driven through the headless GUI (synthetic ImGui 1.86 input),
// their pixels, and the scene cache.
#include <gtest/gtest.h>
#include <imgui.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <thread>

#include "gui_test_driver.hpp"
#include "mapstation/session/session_parts.hpp"
#include "gui_test_session.hpp"
#include "mapstation/gui/step_panels.hpp"
#include "mapstation/io/grid_map_io.hpp"
#include "mapstation/planning/time_model.hpp"
#include "test_data.hpp"

namespace mapstation::gui {
namespace {

constexpr int kW = test::GuiTestDriver::kWidth, kH = test::GuiTestDriver::kHeight;

// The shared driver; a click scrolls the main panel to its widget first (the step sections are long).
struct Driver : test::GuiTestDriver {
  Driver() : GuiTestDriver(test::guiTestPipeline(), test::ClickScroll::IntoPanel) {}
};

// The window for the README ($MAPSTATION_STEP_VIEWS_SCREENSHOTS=folder; nothing otherwise).
void capture(Driver& d, const std::string& file) {
  if (const char* dir = std::getenv("MAPSTATION_STEP_VIEWS_SCREENSHOTS")) d.captureWindow(std::string(dir) + "/" + file);
}

// Presses Run in the step's section, waits for the job and lets the app take its result.
void runFromItsSection(Driver& d, const std::string& step) {
  d.openSection(step);
  d.click(step + "/run");
  d.waitForJob();
}

Rgba pixel(const std::vector<std::uint8_t>& image, int x, int y) {
  const std::size_t i = (static_cast<std::size_t>(y) * kW + x) * 4;
  return {image[i], image[i + 1], image[i + 2], image[i + 3]};
}

std::pair<int, int> project(const OrbitCamera& c, const Eigen::Vector3f& p) {
  const Eigen::Vector4f q = c.viewProjection(kW, kH) * Eigen::Vector4f(p.x(), p.y(), p.z(), 1.f);
  const float nx = q.x() / q.w(), ny = q.y() / q.w();
  return {static_cast<int>((nx * 0.5f + 0.5f) * kW), static_cast<int>((1.f - (ny * 0.5f + 0.5f)) * kH)};
}

std::size_t countNear(const std::vector<std::uint8_t>& image, std::pair<int, int> at, int radius, Rgba colour) {
  std::size_t n = 0;
  for (int y = std::max(0, at.second - radius); y <= std::min(kH - 1, at.second + radius); ++y) {
    for (int x = std::max(0, at.first - radius); x <= std::min(kW - 1, at.first + radius); ++x) n += pixel(image, x, y) == colour;
  }
  return n;
}

std::size_t countAll(const std::vector<std::uint8_t>& image, Rgba colour) {
  std::size_t n = 0;
  for (std::size_t i = 0; i + 3 < image.size(); i += 4) n += Rgba{image[i], image[i + 1], image[i + 2], image[i + 3]} == colour;
  return n;
}

// A straight track whose odometry poses wander sideways: the edges (2 m along x each) pull them
// back, so the optimised trajectory differs clearly from the one before.
std::filesystem::path wanderingSession(const std::string& name) {
  const auto dir = test::freshTempDir(name);
  test::makeGuiTestSession(dir, 5, 0, [](session::Session& s) {
    for (auto& scan : s.scans) scan.odometry->translation().y() = scan.id % 2 ? 0.8 : 0.0;
    s.settings["posegraph"] = {{"init", "poses"}};
  });
  return dir;
}

TEST(StepViews, PosegraphPlotsEveryIterationAndKeepsTheTrajectoryBefore) {
  const auto dir = wanderingSession("step_views_posegraph");
  Driver d;
  ASSERT_TRUE(d.app->openSession(dir));
  d.waitForClouds();
  runFromItsSection(d, "posegraph");
  const PanelState& state = d.app->state();
  ASSERT_TRUE(state.last_figures.count("posegraph"));
  const nlohmann::json& figures = state.last_figures.at("posegraph");
  ASSERT_TRUE(figures.contains("iterations")) << figures.dump();
  const int iterations = figures["iterations"].get<int>();
  ASSERT_GT(iterations, 0);
  // One value per iteration, in order, from the solver's iterations (data, not progress text),
  // ending exactly at the summary's final cost.
  ASSERT_EQ(state.cost_history.size(), static_cast<std::size_t>(iterations));
  for (std::size_t i = 0; i < state.cost_history.size(); ++i) EXPECT_EQ(state.cost_history[i].first, static_cast<int>(i) + 1);
  EXPECT_EQ(costPlot(state.cost_history, true).values.size(), static_cast<std::size_t>(iterations));
  ASSERT_TRUE(figures.contains("final_cost")) << figures.dump();
  EXPECT_EQ(state.cost_history.back().second, figures["final_cost"].get<double>());
  EXPECT_TRUE(d.has("posegraph/plot"));
  EXPECT_LE(state.cost_history.back().second, figures["initial_chi2"].get<double>() + 1e-9);

  // Before/after: the trajectory before is kept and differs from the optimised one.
  ASSERT_TRUE(state.before_positions);
  EXPECT_EQ(state.before_step, "posegraph");
  ASSERT_EQ(state.before_positions->size(), 5u);
  double moved = 0;
  for (const auto& scan : d.app->session().scans) {
    moved = std::max(moved, (scan.bestPose()->translation() - state.before_positions->at(scan.id)).norm());
  }
  EXPECT_GT(moved, 0.3);
  EXPECT_NEAR(state.before_positions->at(1).y(), 0.8, 1e-9);

  // Correction colouring measures against the trajectory before.
  const session::Scan& scan1 = *d.app->session().findScan(1);
  EXPECT_NEAR(correctionSize(scan1, state.before_positions.get()),
              (scan1.bestPose()->translation() - state.before_positions->at(1)).norm(), 1e-12);

  // The ghost: off, no violet; toggled on, violet along the old track (its first segment's middle).
  d.app->state().view = View::Map;
  d.frames(2);
  auto top = [&] {
    OrbitCamera& c = d.app->camera();
    c.topView();
    c.target = Eigen::Vector3f(4.f, 0.4f, 0.5f);
    c.distance = 12.f / std::tan(c.fov_y * 0.5f);
    d.app->state().request_frame = false;
  };
  top();
  d.frames(1);
  EXPECT_EQ(countAll(d.app->renderer().readColor(), palette::kBeforeTrajectory), 0u);
  d.openSection("posegraph");
  d.click("posegraph/ghost");
  EXPECT_TRUE(d.app->state().show_before);
  top();
  d.frames(1);
  const auto image = d.app->renderer().readColor();
  const Eigen::Vector3f mid = (0.5 * (state.before_positions->at(0) + state.before_positions->at(1))).cast<float>();
  EXPECT_GT(countNear(image, project(d.app->camera(), mid), 3, palette::kBeforeTrajectory), 0u);
  // ... and not where the optimised track runs (y = 0, halfway between scans 0 and 1 is 0.4 m away).
  const Eigen::Vector3f after_mid = (0.5 * (d.app->session().scans[0].bestPose()->translation() +
                                           d.app->session().scans[1].bestPose()->translation())).cast<float>();
  EXPECT_EQ(countNear(image, project(d.app->camera(), after_mid), 2, palette::kBeforeTrajectory), 0u);
  capture(d, "gui-posegraph.png");
}

// Issue #18: a decrease from 0.000162164 to 0.000162161 was drawn flat and then as a steep rise.
// The plot shows the excess over the final cost, so the decrease fills the axis, top to bottom,
// in order, on both scales.
TEST(StepViews, CostPlotIsScaledToTheData) {
  const std::vector<std::pair<int, double>> tiny = {{1, 0.000162164}, {2, 0.000162162}, {3, 0.0001621612}, {4, 0.000162161}};
  for (const bool log_scale : {false, true}) {
    SCOPED_TRACE(log_scale ? "log" : "linear");
    const CostPlot p = costPlot(tiny, log_scale);
    ASSERT_EQ(p.values.size(), 4u);
    for (std::size_t i = 1; i < p.values.size(); ++i) EXPECT_LT(p.values[i], p.values[i - 1]);  // a descent, never flat
    EXPECT_EQ(p.values.front(), p.scale_max);  // the start at the top
    EXPECT_EQ(p.values.back(), p.scale_min);   // the final cost at the bottom
    EXPECT_NE(p.axis.find("final"), std::string::npos) << p.axis;
    EXPECT_NE(p.range.find("0.000162161"), std::string::npos) << p.range;
  }
  // Linear: the relative excess itself, (0.000162164 - 0.000162161) / 0.000162161 at the start.
  const CostPlot linear = costPlot(tiny, false);
  EXPECT_NEAR(linear.values.front(), 3e-9 / 0.000162161, 1e-9);
  EXPECT_EQ(linear.values.back(), 0.f);
  EXPECT_EQ(linear.axis, "(cost - final) / final");
  // Log: decades of the excess; the final iteration one decade below the smallest positive one.
  const CostPlot log = costPlot({{1, 101.0}, {2, 2.0}, {3, 1.1}, {4, 1.0}}, true);
  EXPECT_NEAR(log.values[0], 2.0, 1e-6);
  EXPECT_NEAR(log.values[1], 0.0, 1e-6);
  EXPECT_NEAR(log.values[2], -1.0, 1e-6);
  EXPECT_NEAR(log.values[3], -2.0, 1e-6);
  EXPECT_EQ(log.axis, "log10((cost - final) / final)");
  // A final cost of (numerically) 0: the excess is absolute; all equal: a flat line mid-axis.
  EXPECT_EQ(costPlot({{1, 3.0}, {2, 0.0}}, false).axis, "cost - final");
  EXPECT_EQ(costPlot({{1, 2.56}, {2, 1e-3}, {3, 7.97e-24}}, true).axis, "log10(cost - final)");
  const CostPlot flat = costPlot({{1, 5.0}, {2, 5.0}}, true);
  ASSERT_EQ(flat.values.size(), 2u);
  EXPECT_EQ(flat.values[0], flat.values[1]);
  EXPECT_LT(flat.scale_min, flat.values[0]);
  EXPECT_GT(flat.scale_max, flat.values[0]);
  EXPECT_TRUE(costPlot({}, true).values.empty());
}

TEST(StepViews, PlanMotionFollowsTheTimeModel) {
  // An L with a sharp corner (full stop), a long leg reaching v_max, and a repeated vertex.
  const std::vector<Eigen::Vector3d> plan = {{0, 0, 0}, {6, 0, 0}, {6, 0, 0}, {6, 0.5, 0}, {6, 4, 0}};
  planning::KinematicLimits lim;
  const PlanMotion m = makePlanMotion(plan, lim, 0.25);
  std::vector<Eigen::Vector2d> xy;
  for (const auto& p : plan) xy.emplace_back(p.x(), p.y());
  const planning::PathTiming timing = planning::timePath(xy, lim);
  EXPECT_DOUBLE_EQ(m.total_time, timing.total_time);
  for (std::size_t k = 0; k < plan.size(); ++k) {
    EXPECT_LT((robotAt(m, timing.t[k]).position - xy[k]).norm(), 1e-6) << "vertex " << k;
  }
  // From rest the robot accelerates at a_max: s = a t² / 2 until v_max.
  const double t = 0.5 * lim.v_max / lim.a_max;
  EXPECT_NEAR(robotAt(m, t).position.x(), 0.5 * lim.a_max * t * t, 1e-9);
  EXPECT_NEAR(robotAt(m, t).speed, lim.a_max * t, 1e-9);
  // The first leg (6 m) reaches v_max = 1 m/s (needs 2 x 1.67 m): cruising in the middle.
  const double t_mid = 0.5 * timing.t[1];
  EXPECT_NEAR(robotAt(m, t_mid).speed, lim.v_max, 1e-9);
  EXPECT_NEAR(robotAt(m, t_mid).position.x(), 3.0, 1e-6);
  // Stopped at the corner; the end is the end.
  EXPECT_NEAR(m.v[1], 0.0, 1e-6);
  EXPECT_LT((robotAt(m, 1e9).position - xy.back()).norm(), 1e-12);
  EXPECT_NEAR(robotAt(m, timing.total_time).heading, M_PI / 2, 1e-12);
}

// Three scans in an 8 x 5 m room with walls around (map.yaml) and a quick plan setting.
std::filesystem::path plannedSession(const std::string& name) {
  const auto dir = test::freshTempDir(name);
  test::makeGuiTestSession(dir, 3, 0, [&dir](session::Session& s) {
    test::addRoomGridAndQuickPlan(dir, s);
  });
  return dir;
}

TEST(StepViews, PlanAnimationMovesTheRobotAtTheModelledSpeed) {
  const auto dir = plannedSession("step_views_plan");
  Driver d;
  ASSERT_TRUE(d.app->openSession(dir));
  d.waitForClouds();
  runFromItsSection(d, "plan");
  ASSERT_FALSE(d.app->session().plan.empty()) << d.app->state().last_summary["plan"];
  d.frames(2);
  ASSERT_TRUE(d.app->state().plan_motion);
  // The plan as the step made it (the session's, written by the next save), timed by
  // core/planning directly with the limits the plan step used.
  const auto plan_data = session::planOf(d.app->session());
  const std::vector<Eigen::Vector3d> plan = parsePlanCsv(plan_data->csv, d.app->session().plan);
  ASSERT_GE(plan.size(), 4u);
  std::vector<Eigen::Vector2d> xy;
  for (const auto& p : plan) xy.emplace_back(p.x(), p.y());
  const nlohmann::json report = plan_data->report;
  planning::KinematicLimits lim;
  lim.v_max = report["options"]["v_max"].get<double>();
  lim.a_max = report["options"]["a_max"].get<double>();
  lim.sharp_turn_deg = report["options"]["sharp_turn_deg"].get<double>();
  const planning::PathTiming timing = planning::timePath(xy, lim);
  EXPECT_NEAR(d.app->state().plan_motion->total_time, timing.total_time, 1e-9);
  EXPECT_NEAR(timing.total_time, report["coverage_time_s"].get<double>(), 1e-6);

  // Play at a speed that lands on vertex k after N frames of the fixed headless DeltaTime.
  const std::size_t k = plan.size() / 2;
  const int frames = 30;
  const float dt = 1.0f / 30.0f;  // GuiApp's headless io.DeltaTime
  d.app->state().view = View::Plan;
  d.app->state().request_frame = true;
  d.app->state().plan_speed = static_cast<float>(timing.t[k] / (frames * static_cast<double>(dt)));
  d.click("plan/play");
  ASSERT_TRUE(d.app->state().plan_playing);
  EXPECT_DOUBLE_EQ(d.app->state().plan_time, 0.0);
  d.frames(frames);
  const double played = frames * static_cast<double>(dt) * static_cast<double>(d.app->state().plan_speed);
  EXPECT_NEAR(d.app->state().plan_time, played, 1e-9);
  const auto robot = animatedRobot(d.app->state());
  ASSERT_TRUE(robot);
  EXPECT_LT((robot->position - xy[k]).norm(), 1e-3) << "robot at " << robot->position.transpose() << ", vertex " << k << " at "
                                                    << xy[k].transpose();
  EXPECT_NEAR(robot->radius, 0.3, 1e-12);

  // Paused mid-way, its colour is drawn where it is, with the driven path bright and the rest dim.
  d.click("plan/play");
  EXPECT_FALSE(d.app->state().plan_playing);
  const double paused_at = d.app->state().plan_time;
  d.frames(3);
  EXPECT_DOUBLE_EQ(d.app->state().plan_time, paused_at);
  const auto now = animatedRobot(d.app->state());
  ASSERT_TRUE(now);
  const auto image = d.app->renderer().readColor();
  // The plan lies just above the grid quad (z 0.05 in the plan view).
  const Eigen::Vector3f at(static_cast<float>(now->position.x()), static_cast<float>(now->position.y()), 0.05f);
  EXPECT_GT(countNear(image, project(d.app->camera(), at), 6, palette::kRobot), 0u);
  EXPECT_GT(countAll(image, palette::kRobot), 20u);
  EXPECT_GT(countAll(image, palette::kPlan), 10u);
  EXPECT_GT(countAll(image, palette::kPlanAhead), 10u);
  // For the screenshot: the room right of the panels, robot included.
  OrbitCamera& c = d.app->camera();
  c.topView();
  c.target = Eigen::Vector3f(1.2f, -0.6f, 0.f);
  c.distance = 4.2f / std::tan(c.fov_y * 0.5f);
  d.app->state().request_frame = false;
  d.frames(1);
  capture(d, "gui-plan-animation.png");
}

TEST(StepViews, SceneCacheRebuildsOnlyWhenSomethingMoved) {
  const auto dir = plannedSession("step_views_cache");
  session::Session s = session::loadSession(dir);
  DisplayCloudCache clouds;
  auto pts = std::make_shared<DisplayPoints>(DisplayPoints{Eigen::Vector4f(0, 0, 0, 1), Eigen::Vector4f(1, 0, 0, 1)});
  for (const auto& scan : s.scans) clouds.put(scan.id, pts);
  SessionFiles files;
  files.refresh(s);
  ASSERT_TRUE(files.grid);
  SceneCache cache;
  SceneOptions options;
  options.view = View::Map;
  const Scene* first = &cache.update(s, clouds, files, options);
  EXPECT_EQ(cache.builds(), 1u);
  EXPECT_EQ(cache.gridBuilds(), 1u);
  const std::size_t lines = first->lines.size(), layers = first->points.size();
  const auto grid_cells = first->grid->cells;
  const Scene* again = &cache.update(s, clouds, files, options);
  EXPECT_EQ(again, first);
  EXPECT_EQ(cache.builds(), 1u);  // nothing changed: the same scene, not rebuilt
  EXPECT_EQ(again->lines.size(), lines);
  EXPECT_EQ(again->points.size(), layers);
  // The same content as an uncached build.
  const Scene fresh = buildScene(s, clouds, files, options);
  ASSERT_EQ(fresh.lines.size(), again->lines.size());
  for (std::size_t i = 0; i < fresh.lines.size(); ++i) {
    ASSERT_EQ(fresh.lines[i].vertices.size(), again->lines[i].vertices.size());
    for (std::size_t j = 0; j < fresh.lines[i].vertices.size(); ++j) {
      EXPECT_EQ(fresh.lines[i].vertices[j].position, again->lines[i].vertices[j].position);
    }
  }
  EXPECT_EQ(fresh.grid->cells, again->grid->cells);

  // A pose revision bump rebuilds (a moved scan moves its layer and the trajectory), the grid stays.
  s.scans[1].odometry->translation().y() += 1.0;
  ++s.revisions.poses;
  const Scene& moved = cache.update(s, clouds, files, options);
  EXPECT_EQ(cache.builds(), 2u);
  EXPECT_EQ(cache.gridBuilds(), 1u);
  EXPECT_NEAR(moved.points[1].model(1, 3), s.scans[1].odometry->translation().y(), 1e-6);
  EXPECT_EQ(moved.grid->cells, grid_cells);
  // An option change rebuilds too; a grid revision rebuilds the cells.
  options.selected_scan = 2;
  cache.update(s, clouds, files, options);
  EXPECT_EQ(cache.builds(), 3u);
  ++s.revisions.grid;
  files.refresh(s);
  cache.update(s, clouds, files, options);
  EXPECT_EQ(cache.builds(), 4u);
  EXPECT_EQ(cache.gridBuilds(), 2u);

  // The animated robot is replaced every frame without a rebuild.
  {
    std::ofstream csv(dir / "plan.csv");
    csv << "x,y,t\n0,0,0\n3,0,4\n3,2,8\n";
  }
  s.plan = "plan.csv";
  ++s.revisions.plan;
  files.refresh(s);
  ASSERT_EQ(files.plan.size(), 3u);
  const Scene& planned = cache.update(s, clouds, files, options);
  const std::size_t static_lines = planned.lines.size();
  const std::uint64_t builds = cache.builds();
  SceneOptions::Robot robot;
  robot.position = Eigen::Vector2d(1.0, 0.0);
  options.robot = robot;
  cache.update(s, clouds, files, options);  // the plan leaves the static part: one rebuild
  EXPECT_EQ(cache.builds(), builds + 1);
  const Scene& a = cache.update(s, clouds, files, options);
  EXPECT_EQ(a.lines.size(), static_lines - 1 + 4);  // plan split in two, robot outline and disc
  const std::uint64_t revision = a.lines.back().revision;
  options.robot->position = Eigen::Vector2d(2.0, 0.0);
  const Scene& b = cache.update(s, clouds, files, options);
  EXPECT_EQ(cache.builds(), builds + 1);
  EXPECT_EQ(b.lines.size(), static_lines - 1 + 4);
  EXPECT_NE(b.lines.back().revision, revision);
  EXPECT_FLOAT_EQ(b.lines.back().vertices[0].position.x(), 2.0f);
}

}  // namespace
}  // namespace mapstation::gui

namespace mapstation::gui {
namespace {

// Screenshots on a real session: MAPSTATION_STEP_VIEWS_DEMO=<a copy of demo-out/garage> and
// MAPSTATION_STEP_VIEWS_SCREENSHOTS=folder. Runs flatten and plan when the session has no plan;
// those steps (and the GUI's autosave) write into the session folder, so give it a copy.
TEST(StepViews, DemoScreenshots) {
  const char* demo = std::getenv("MAPSTATION_STEP_VIEWS_DEMO");
  if (!demo || !std::getenv("MAPSTATION_STEP_VIEWS_SCREENSHOTS")) GTEST_SKIP() << "set MAPSTATION_STEP_VIEWS_DEMO and _SCREENSHOTS";
  Driver d;
  ASSERT_TRUE(d.app->openSession(demo));
  for (int i = 0; i < 20000 && d.app->cloudLoader().running(); ++i) {
    d.app->frame();
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  d.frames(2);
  runFromItsSection(d, "posegraph");
  ASSERT_TRUE(d.app->state().before_positions);
  d.click("posegraph/ghost");
  d.app->state().coloring = PointColoring::Correction;
  d.app->state().view = View::Map;
  d.app->state().request_top_view = true;
  d.frames(3);
  capture(d, "gui-posegraph.png");
  d.click("header/posegraph");  // close it again
  for (const char* step : {"flatten", "plan"}) {  // a grid map and a plan when the session has none
    if (!d.app->session().plan.empty()) break;
    if (std::string(step) == "flatten" && !d.app->session().grid_map.empty()) continue;
    ASSERT_EQ(d.app->jobs().start(step, d.app->session()), "");
    d.waitForJob();
  }
  d.frames(3);
  d.openSection("plan");
  ASSERT_TRUE(d.app->state().plan_motion);
  d.app->state().view = View::Plan;
  d.app->state().request_frame = true;
  d.click("plan/play");
  d.app->state().plan_time = 0.45 * d.app->state().plan_motion->total_time;
  d.frames(5);
  capture(d, "gui-plan-animation.png");
}

}  // namespace
}  // namespace mapstation::gui
