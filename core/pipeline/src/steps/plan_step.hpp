#pragma once
// The pipeline step "plan": a full-coverage path on the session's grid map (session.grid_map),
// with the map's no-go zones (<yaml stem>.nogo.png) as obstacles. Writes the path CSV (x,y,t) and
// its JSON report under new, unique names in the session folder (plan.csv, plan-2.csv, ...; an
// undo leaves the files and restores the previous session.plan) and sets session.plan.
#include <memory>
#include <nlohmann/json.hpp>

#include "mapstation/pipeline/plan_options.hpp"
#include "mapstation/pipeline/step.hpp"
#include "mapstation/planning/coverage_planner.hpp"

namespace mapstation::pipeline {

// Options: the fields of planOptionTable() (mapstation/pipeline/plan_options.hpp).
std::unique_ptr<Step> makePlanStep(const nlohmann::json& options);

}  // namespace mapstation::pipeline
