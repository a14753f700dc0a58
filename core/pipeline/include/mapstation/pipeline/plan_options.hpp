#pragma once
// The field table of planning::CoveragePlanOptions (core/planning's options), shared by the plan
// step's JSON settings, `mapstation plan`'s flags, the GUI and the help text. It lives here, not
// in core/planning, so the planner's algorithm files stay as they are.
#include <nlohmann/json.hpp>

#include "mapstation/options/option_table.hpp"
#include "mapstation/planning/coverage_planner.hpp"

namespace mapstation::pipeline {

// radius, v_max (older name vmax), a_max (amax), sharp_turn_deg, overlap, start, seed,
// generations, time_limit, planner, min_cell_area (min_cell_lane_areas), rounded_turns; "budget"
// of older sessions is checked and ignored.
const options::OptionTable<planning::CoveragePlanOptions>& planOptionTable();

// The table's read plus CoveragePlanOptions::validate(); std::invalid_argument naming the key.
planning::CoveragePlanOptions planOptionsFromJson(const nlohmann::json& options);
nlohmann::json planOptionsToJson(const planning::CoveragePlanOptions& options);

}  // namespace mapstation::pipeline
