#pragma once
// What a coverage plan is written as: the path CSV (x,y,t), the JSON report and a picture of the
// map with the cells and the path.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "mapstation/geometry/occupancy_grid.hpp"
#include "mapstation/planning/coverage_planner.hpp"

namespace mapstation::planning {

// "x,y,t" header, one vertex a line (map frame metres, seconds).
std::string planCsv(const CoveragePlan& plan);

// coverage_time_s, length_m, turns, covered_fraction, collisions, runtime_s and the details.
nlohmann::json planReport(const CoveragePlan& plan, const CoveragePlanOptions& options);

// PNG: free white, occupied black, unknown gray, no-go red tint, cells in pastel colours, the
// sweeps in blue, transfers and fill-in runs in orange, the start green. Throws std::runtime_error
// naming the file when it cannot be written.
void writePlanImage(const std::filesystem::path& png, const geometry::OccupancyGrid& grid,
                    const std::vector<std::uint8_t>& nogo, const CoveragePlan& plan);

}  // namespace mapstation::planning
