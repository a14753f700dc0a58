#pragma once
// One export of one part of a session (poses, merged map, grid map, plan and what derives from
// the plan), the single entry point `mapstation export` and the GUI's Export panel both call, so
// the same session gives the same files from either. The part-specific writers are in
// map_export.hpp, pose_export.hpp and session_file_export.hpp; this file picks one, says why a
// part cannot be exported from a session (the GUI disables it with that reason) and words the
// line both print.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "mapstation/pipeline/map_export.hpp"
#include "mapstation/pipeline/pose_export.hpp"
#include "mapstation/pipeline/progress.hpp"
#include "mapstation/session/session.hpp"

namespace mapstation::pipeline {

enum class ExportPart {
  Poses,       // TUM / KITTI / g2o
  Map,         // .pcd .ply .las .laz .bin
  Grid,        // map_server YAML with its image beside it
  Plan,        // the path CSV (x,y,t)
  PlanReport,  // the plan's JSON report
  PlanImage,   // PNG: the grid with the path drawn on it
  RobotPath,   // .yaml (nav_msgs/Path-like) or .csv (x,y,yaw,speed,t)
};
constexpr ExportPart kAllExportParts[] = {ExportPart::Poses,      ExportPart::Map,       ExportPart::Grid,
                                          ExportPart::Plan,       ExportPart::PlanReport, ExportPart::PlanImage,
                                          ExportPart::RobotPath};
const char* exportPartName(ExportPart part);  // "poses", "map", "grid", "plan", "plan report", ...
// The output extensions a part accepts (lower case, with the dot), the first the default.
std::vector<std::string> exportExtensions(ExportPart part);

struct ExportRequest {
  ExportPart part = ExportPart::Map;
  std::filesystem::path output;
  session::PoseSet pose_set = session::PoseSet::Refined;  // Poses
  PoseExportFormat pose_format = PoseExportFormat::Tum;   // Poses
  MapExportOptions map;                                   // Map
  std::string grid_image;  // Grid: ".pgm" or ".png" (made from the grid), "" the session's image as it is
};

struct ExportResult {
  std::vector<std::filesystem::path> written;
  std::string summary;                // the line `mapstation export` prints and the GUI logs
  std::vector<std::string> warnings;  // the readers' and writers' warnings
};

// Why `part` cannot be exported from `session` ("the session has no plan yet (run the plan
// step)"), or "" when it can. Cheap: looks at what the session names, reads no file. `set` is the
// pose set for ExportPart::Poses.
std::string exportUnavailable(const session::Session& session, ExportPart part,
                              session::PoseSet set = session::PoseSet::Refined);

// Writes the part (every file atomically). Throws ExportError for a part the session lacks or an
// output whose extension the part does not take, io::IoError naming the file for a read or write
// failure, Cancelled when progress is cancelled (the map, between scans). The session is not
// changed: the grid and plan held in memory (edited, not saved yet) are exported as they are.
ExportResult exportPart(const session::Session& session, const ExportRequest& request, Progress& progress);

}  // namespace mapstation::pipeline
