// Which parts of the session each step reads or replaces (see step_inputs.hpp). Read off the
// steps' run(): what they take from the snapshot, and what their patch writes. A part a step
// writes counts as well: applying its result over an edit made meanwhile would undo that edit.
#include "mapstation/gui/step_inputs.hpp"

#include "mapstation/gui/job_runner.hpp"

namespace mapstation::gui {
namespace {

SessionParts none() {
  SessionParts p;
  p.scans = p.poses = p.edges = p.loops = p.grid = p.plan = p.deletions = false;
  return p;
}

}  // namespace

SessionParts stepDependsOn(const std::string& step) {
  SessionParts p = none();
  p.settings_keys = {step};
  if (step == "odometry") {
    // The scans' points and times, the IMU settings; writes the odometry poses and edges.
    p.scans = p.poses = p.edges = true;
    p.settings_keys.push_back("imu");
  } else if (step == "loops") {
    // Candidates by the current poses, verified against the odometry edges; writes the loops.
    p.scans = p.poses = p.edges = p.loops = true;
  } else if (step == "align") {
    // The two scans and the loop's guess; writes the loop list.
    p.scans = p.poses = p.loops = true;
  } else if (step == "posegraph" || step == "refine") {
    // Poses, edges and loops (refine also the raw points); writes poses and loop flags. Neither
    // reads the grid or the crop edits.
    p.scans = p.poses = p.edges = p.loops = true;
  } else if (step == "flatten") {
    // The points (less the crop edits) at their poses; replaces the grid.
    p.scans = p.poses = p.deletions = p.grid = true;
  } else if (step == "plan") {
    // The grid (with its no-go layer); replaces the plan.
    p.grid = p.plan = true;
  } else {
    p = SessionParts{};  // unknown: everything
    p.settings_keys = {step};
  }
  return p;
}

nlohmann::json settingsRead(const std::string& step, const session::Session& session) {
  nlohmann::json out = nlohmann::json::object();
  for (const std::string& key : stepDependsOn(step).settings_keys) {
    const auto it = session.settings.is_object() ? session.settings.find(key) : session.settings.end();
    out[key] = session.settings.is_object() && it != session.settings.end() ? *it : nlohmann::json(nullptr);
  }
  return out;
}

std::string changedInputs(const std::string& step, const session::Revisions& before, const nlohmann::json& settings_before,
                          const session::Session& now) {
  const SessionParts p = stepDependsOn(step);
  const session::Revisions& r = now.revisions;
  std::vector<std::string> changed;
  if (p.scans && before.scans != r.scans) changed.push_back("the scans");
  if (p.poses && before.poses != r.poses) changed.push_back("the poses");
  if (p.edges && before.edges != r.edges) changed.push_back("the edges");
  if (p.loops && before.loops != r.loops) changed.push_back("the loop closures");
  if (p.grid && before.grid != r.grid) changed.push_back("the grid");
  if (p.plan && before.plan != r.plan) changed.push_back("the plan");
  if (p.deletions && before.deletions != r.deletions) changed.push_back("the crop edits");
  // Settings by content: Apply on another step's parameters leaves this step's alone.
  if (before.settings != r.settings && settingsRead(step, now) != settings_before) changed.push_back("its parameters");
  std::string text;
  for (std::size_t i = 0; i < changed.size(); ++i) {
    text += (i == 0 ? "" : i + 1 == changed.size() ? " and " : ", ") + changed[i];
  }
  return text;
}

std::string gridLockReason(const TaskProgress& job) {
  if (!job.running || !stepDependsOn(job.name).grid) return {};
  return job.name + " is running: it " + (job.name == "flatten" ? "replaces" : "reads") +
         " the grid, so the brushes and polygons wait until it has ended";
}

}  // namespace mapstation::gui
