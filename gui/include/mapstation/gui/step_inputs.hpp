#pragma once
// What a step's result depends on: the parts of the session the step reads or replaces. A job
// runs on a snapshot while the operator goes on editing; its result is refused only when one of
// those parts changed meanwhile (#18: a grid stroke threw away a 28 s refine, which never reads
// the grid). The grid editor is locked while a job that reads or writes the grid runs.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "mapstation/session/session.hpp"

namespace mapstation::gui {

struct TaskProgress;

// Parts of the session, as counted by session::Revisions. An unknown step depends on all.
struct SessionParts {
  bool scans = true, poses = true, edges = true, loops = true, grid = true, plan = true;
  bool deletions = true;                   // crop edits (the point clouds as flatten reads them)
  std::vector<std::string> settings_keys;  // the keys of session.settings the step reads
};

SessionParts stepDependsOn(const std::string& step);

// The settings a step reads (its SessionParts::settings_keys), as they are in `session`: kept
// with the job, so a change of another step's parameters does not spoil it.
nlohmann::json settingsRead(const std::string& step, const session::Session& session);

// "" when none of the parts `step` depends on changed between the snapshot (its revisions and
// `settings_before`, from settingsRead) and `now`; else the parts that did ("the grid",
// "the poses and the loop closures").
std::string changedInputs(const std::string& step, const session::Revisions& before, const nlohmann::json& settings_before,
                          const session::Session& now);

// Why the grid cannot be edited while `job` runs ("flatten is running: it replaces the grid");
// "" when no job runs or the running one neither reads nor writes the grid.
std::string gridLockReason(const TaskProgress& job);

}  // namespace mapstation::gui
