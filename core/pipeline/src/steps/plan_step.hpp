#pragma once
// The pipeline step "plan": a full-coverage path on the session's grid map (session.grid_map),
// with the map's no-go zones (<yaml stem>.nogo.png) as obstacles. Writes the path CSV (x,y,t) and
// its JSON report under new, unique names in the session folder (plan.csv, plan-2.csv, ...; an
// undo leaves the files and restores the previous session.plan) and sets session.plan.
#include <memory>
#include <nlohmann/json.hpp>

#include "mapstation/pipeline/step.hpp"
#include "mapstation/planning/coverage_planner.hpp"

namespace mapstation::pipeline {

// Options: radius (m), vmax (m/s), amax (m/s²), overlap ([0, 0.9]), start ([x, y] in the map frame,
// m), seed (integer), generations (the tour search's budget: the same plan on any machine),
// time_limit (s, a wall-clock cap that can only cut the search short; 0 = none); "budget" of older
// sessions is accepted and ignored. Unknown keys, wrong types and invalid values throw
// std::invalid_argument naming the key.
planning::CoveragePlanOptions planOptionsFromJson(const nlohmann::json& options);
nlohmann::json planOptionsToJson(const planning::CoveragePlanOptions& options);

std::unique_ptr<Step> makePlanStep(const nlohmann::json& options);

}  // namespace mapstation::pipeline
