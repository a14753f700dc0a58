#pragma once
// Coverage planning on a ROS map_server map file: what `mapstation plan` and the plan step share.
// Reads MAP.yaml (gray 205 planned as unknown when the YAML's thresholds would make it free,
// unless keep_thresholds), its no-go mask (<stem>.nogo.png, when it exists) as obstacles, and
// plans. A PlanningError comes back as std::runtime_error naming the map; unreadable files throw
// io::IoError naming the file.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "mapstation/geometry/occupancy_grid.hpp"
#include "mapstation/planning/coverage_planner.hpp"

namespace mapstation::pipeline {

struct PlannedMap {
  geometry::OccupancyGrid grid;
  std::vector<std::uint8_t> nogo;  // empty without a mask
  std::size_t nogo_cells = 0;
  std::filesystem::path nogo_file;  // the mask read, empty without one
  bool gray205_as_unknown = false;  // the YAML's thresholds were overridden
  std::vector<std::string> warnings;  // of the map reader
  planning::CoveragePlan plan;
};

PlannedMap planOnMapFile(const std::filesystem::path& yaml, const planning::CoveragePlanOptions& options,
                         bool keep_thresholds = false);

}  // namespace mapstation::pipeline
