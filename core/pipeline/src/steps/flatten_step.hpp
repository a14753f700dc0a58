#pragma once
// The pipeline step "flatten": the session's scans, each placed by its best pose (or the pose
// set named by "poses"), flattened into a 2D occupancy grid (mapping::Flattener). The grid is
// written as a new ROS map_server YAML + PGM in the session folder, `grid/map_<n>.yaml` with
// the first n whose files do not exist yet (so no file the saved session references is ever
// overwritten), or to "output" when given; the returned patch sets session.grid_map to it.
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "mapstation/mapping/flatten.hpp"
#include "mapstation/options/option_table.hpp"
#include "mapstation/pipeline/step.hpp"

namespace mapstation::pipeline {

struct FlattenStepOptions {
  mapping::FlattenOptions flatten;
  std::string poses = "best";  // best | initial | odometry | optimized | refined
  std::string output;          // empty: a new grid/map_<n>.yaml
};
// The field table of the options below.
const options::OptionTable<FlattenStepOptions>& flattenStepOptionTable();
FlattenStepOptions flattenStepOptionsFromJson(const nlohmann::json& options);

// Options: FlattenOptions fields by name (resolution, min_height, max_height, floor_cell,
// max_floor_slope_deg, floor_step_tolerance, floor_tolerance, min_floor_points,
// min_obstacle_points, min_range, max_range, trace_rays, ray_max_height, ray_voxel_cells, deskew,
// margin_cells), plus "poses": "best" (default: refined, else optimized, odometry, initial)
// or one pose set by name, and "output": a YAML path (absolute or relative to the session
// folder; default a new grid/map_<n>.yaml). Unknown keys, wrong types and invalid values throw
// std::invalid_argument naming the key.
mapping::FlattenOptions flattenOptionsFromJson(const nlohmann::json& options);

// The StepFactory of "flatten" (throws std::invalid_argument for bad options).
std::unique_ptr<Step> makeFlattenStep(const nlohmann::json& options);

}  // namespace mapstation::pipeline
