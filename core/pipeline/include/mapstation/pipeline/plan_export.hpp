#pragma once
// What derives from a session's coverage plan besides its CSV: the JSON report the plan step
// wrote beside it, a picture of the grid with the path, and the path for a robot (headings and
// speeds). The session keeps only the path (x, y, t) and the report, so the picture draws the
// path in one colour (the cells are not stored) and the robot path's speeds are the time model's,
// solved from the stored times under the limits the plan was made with (a warning counts the
// segments whose time the model cannot give).
#include <filesystem>
#include <string>
#include <vector>

#include "mapstation/pipeline/session_file_export.hpp"
#include "mapstation/planning/coverage_planner.hpp"
#include "mapstation/session/session.hpp"

namespace mapstation::pipeline {

// The plan as stored (path and times from the CSV), with the speeds at the vertices solved from
// the stored times under the time model and the limits of the plan's report (else the session's
// plan settings, else the planner's defaults): the session keeps no speeds. On the demo plan they
// are within 0.033 m/s (mean 0.002 m/s) of the planner's own. ExportError when the session has no
// plan; segments whose time the model cannot give (another tool's plan) are counted in a warning.
// io::IoError naming the CSV for a bad file.
planning::CoveragePlan storedPlan(const session::Session& session, std::vector<std::string>* warnings = nullptr);

// `<output>.json`: the report as the plan step wrote it. ExportError when there is none.
FileExportReport exportPlanReport(const session::Session& session, const std::filesystem::path& output_json);
// PNG of the session's grid (no-go cells tinted) with the path. ExportError without grid or plan.
FileExportReport exportPlanImage(const session::Session& session, const std::filesystem::path& output_png);
// .yaml (planning::planRobotPathYaml) or .csv (planning::planRobotPathCsv), by the extension.
FileExportReport exportRobotPath(const session::Session& session, const std::filesystem::path& output,
                                 std::vector<std::string>* warnings = nullptr);

}  // namespace mapstation::pipeline
