#pragma once
// The Pose graph and Plan panels: what a step reported, drawn for the operator. Pose graph: the
// cost per iteration (live while the solver runs, from its progress reports), initial -> final
// chi², termination, and the before/after toggle (the trajectory before the last run as a ghost).
// Plan: the robot parameters and the plan's figures, and an animation of the robot driving the
// path at the speed of core/planning's rest-to-rest time model.
#include <Eigen/Core>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "mapstation/gui/job_runner.hpp"
#include "mapstation/gui/panels.hpp"
#include "mapstation/planning/time_model.hpp"

namespace mapstation::gui {

// ---- Pose graph --------------------------------------------------------------------------------

// Reads the job's new solver iterations (core/common's Iteration, solver "posegraph") into
// state.cost_history while a posegraph run goes on (a new run starts a new history). Call once a
// frame, before the finished job is taken.
void collectIterationCosts(const JobRunner& jobs, PanelState& state);

// Best-pose positions of every scan that has one: what the ghost trajectory keeps.
std::shared_ptr<const std::map<session::ScanId, Eigen::Vector3d>> trajectoryPositions(const session::Session& session);

// The cost plot scaled to the data. A solver's last iterations change the cost by parts per
// million (0.000162164 -> 0.000162161), which a plot of the cost itself, or of its log, cannot
// show in float and a few pixels, so the plot shows how far each cost is above the final one,
// relative to it: (cost - final) / final, linear, or its log10 when `log_scale` (the final
// iteration itself, 0 above, sits one decade below the smallest positive excess: the bottom).
// With a final cost of (numerically) 0 the excess is absolute. The axis spans the values.
struct CostPlot {
  std::vector<float> values;  // one per iteration, in order
  float scale_min = 0.f, scale_max = 1.f;
  std::string axis;           // what the values are: "log10((cost - final) / final)", ...
  std::string range;          // the final cost and the first iteration's excess, for the overlay
};
CostPlot costPlot(const std::vector<std::pair<int, double>>& history, bool log_scale);

void drawPosegraphPanel(const PanelContext& context, PanelState& state, UiCommands& commands);
// The generic refine panel plus the same before/after controls.
void drawRefinePanel(const PanelContext& context, PanelState& state, UiCommands& commands);

// ---- Plan --------------------------------------------------------------------------------------

// The plan's motion under the time model: time and speed at every vertex. Times come from
// planning::timePath; the speed at each vertex is the one for which planning::segmentTime gives
// exactly that segment's time (solved forward from rest), so the profile between two vertices
// is the model's: accelerate at a_max, cruise at v_max, brake at a_max.
struct PlanMotion {
  std::vector<Eigen::Vector2d> path;  // the plan's vertices (repeats allowed)
  std::vector<double> t, v;           // s and m/s at each vertex
  std::vector<double> distance;       // m driven at each vertex
  planning::KinematicLimits limits;
  double radius = 0.25;               // coverage footprint, m
  double total_time = 0.0, length = 0.0;
};
PlanMotion makePlanMotion(const std::vector<Eigen::Vector3d>& plan, const planning::KinematicLimits& limits, double radius);

struct RobotPose {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  double heading = 0.0;      // rad, along the current segment
  double speed = 0.0;        // m/s
  double distance = 0.0;     // m driven
  std::size_t segment = 0;   // between vertices segment and segment + 1
};
// Where the robot is `time` seconds into the plan (clamped to [0, total_time]).
RobotPose robotAt(const PlanMotion& motion, double time);

// The limits and radius the plan was made with: its report's options when the plan has one,
// else the session's plan settings, else the planner's defaults.
planning::KinematicLimits planLimits(const session::Session& session, const nlohmann::json& report, double* radius);

// Rebuilds state.plan_motion when the plan moved, and advances the animation by `dt` seconds of
// real time (times the speed multiplier) while playing. Call every frame, panel open or not.
void updatePlanAnimation(const PanelContext& context, PanelState& state, double dt);

// The robot for the scene (SceneOptions::robot) when the animation is on.
std::optional<SceneOptions::Robot> animatedRobot(const PanelState& state);

void drawPlanPanel(const PanelContext& context, PanelState& state, UiCommands& commands);

// Fills the scene options these panels drive (ghost trajectory, correction reference, robot).
void applyStepViewOptions(const PanelState& state, SceneOptions& options);

}  // namespace mapstation::gui
