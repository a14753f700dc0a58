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

// A coordinate as planCsv writes it (%.4f: 0.1 mm) and a reader parses it back. The planner keeps
// its path in these values, so that the time it reports is the time of the path as written: the
// CSV re-timed (the GUI's animation, the checker) gives the same time, not one off by the rounding
// of the short chords of a rounded corner.
double asWrittenInCsv(double metres);

// The path for a robot: one pose per vertex with its heading (the direction of the segment the
// robot drives next; the last keeps the one it arrived with), the time-model speed it passes the
// vertex at (0 at the ends and at every full stop, where it turns in place) and the time.
// planRobotPathYaml is shaped like a nav_msgs/Path (header.frame_id, poses[] with header.stamp and
// pose.position / pose.orientation as a quaternion about z) plus `speed` and `yaw` per pose;
// planRobotPathCsv is "x,y,yaw,speed,t" (m, m, rad, m/s, s).
std::string planRobotPathYaml(const CoveragePlan& plan, const std::string& frame_id = "map");
std::string planRobotPathCsv(const CoveragePlan& plan);

// coverage_time_s, length_m, turns, covered_fraction, collisions, runtime_s and the details.
nlohmann::json planReport(const CoveragePlan& plan, const CoveragePlanOptions& options);

// PNG: free white, occupied black, unknown gray, no-go red tint, cells in pastel colours, the
// sweeps in blue, transfers and fill-in runs in orange, the start green. Written by io::writePng
// (atomically); throws io::IoError (a std::runtime_error) naming the file when it cannot be written.
void writePlanImage(const std::filesystem::path& png, const geometry::OccupancyGrid& grid,
                    const std::vector<std::uint8_t>& nogo, const CoveragePlan& plan);

}  // namespace mapstation::planning
