#include "mapstation/pipeline/session_export.hpp"

#include <algorithm>
#include <cctype>

#include "mapstation/pipeline/plan_export.hpp"
#include "mapstation/pipeline/session_file_export.hpp"

namespace mapstation::pipeline {
namespace {

namespace fs = std::filesystem;

std::string lowerExtension(const fs::path& file) {
  std::string ext = file.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

// The pose formats write any extension (a TUM file is often .txt); the grid and plan copies keep
// the name given. The writers that pick a format by extension are checked here, before any work.
void checkExtension(const ExportRequest& request) {
  const auto& r = request;
  if (r.output.empty()) throw ExportError("no output file given");
  // (The map's writer checks its own extension first, with the list of point-cloud formats.)
  if (r.part != ExportPart::PlanReport && r.part != ExportPart::PlanImage &&
      r.part != ExportPart::RobotPath) {
    return;
  }
  const std::vector<std::string> allowed = exportExtensions(r.part);
  if (std::find(allowed.begin(), allowed.end(), lowerExtension(r.output)) != allowed.end()) return;
  std::string list;
  for (const auto& e : allowed) list += (list.empty() ? "" : ", ") + e;
  throw ExportError(r.output.string() + ": the " + exportPartName(r.part) + " is written as " + list);
}

bool anyScanHas(const session::Session& session, session::PoseSet set) {
  return std::any_of(session.scans.begin(), session.scans.end(), [set](const session::Scan& s) { return s.pose(set).has_value(); });
}

}  // namespace

const char* exportPartName(ExportPart part) {
  switch (part) {
    case ExportPart::Poses: return "poses";
    case ExportPart::Map: return "map";
    case ExportPart::Grid: return "grid map";
    case ExportPart::Plan: return "plan";
    case ExportPart::PlanReport: return "plan report";
    case ExportPart::PlanImage: return "plan picture";
    case ExportPart::RobotPath: return "robot path";
  }
  return "?";
}

std::vector<std::string> exportExtensions(ExportPart part) {
  switch (part) {
    case ExportPart::Poses: return {".txt", ".tum", ".kitti", ".g2o"};
    case ExportPart::Map: return {".pcd", ".ply", ".las", ".laz", ".bin"};
    case ExportPart::Grid: return {".yaml", ".yml"};
    case ExportPart::Plan: return {".csv"};
    case ExportPart::PlanReport: return {".json"};
    case ExportPart::PlanImage: return {".png"};
    case ExportPart::RobotPath: return {".yaml", ".yml", ".csv"};
  }
  return {};
}

std::string exportUnavailable(const session::Session& session, ExportPart part, session::PoseSet set) {
  switch (part) {
    case ExportPart::Poses:
      if (session.scans.empty()) return "the session has no scans";
      if (!anyScanHas(session, set)) return std::string("no scan has ") + session::poseSetName(set) + " poses yet";
      return {};
    case ExportPart::Map:
      if (session.scans.empty()) return "the session has no scans";
      for (const auto& scan : session.scans) {
        if (!scan.bestPose()) return "scan " + std::to_string(scan.id) + " has no pose yet (run the odometry step)";
      }
      return {};
    case ExportPart::Grid:
      return session.grid_map.empty() ? "the session has no grid map yet (run the flatten step)" : "";
    case ExportPart::Plan:
    case ExportPart::RobotPath:
      return session.plan.empty() ? "the session has no plan yet (run the plan step)" : "";
    case ExportPart::PlanReport:
      if (session.plan.empty()) return "the session has no plan yet (run the plan step)";
      if (session.plan_data && session.plan_data->report.is_null()) return "the session's plan has no report";
      return {};
    case ExportPart::PlanImage:
      if (session.plan.empty()) return "the session has no plan yet (run the plan step)";
      if (session.grid_map.empty()) return "the session has no grid map to draw the plan on (run the flatten step)";
      return {};
  }
  return {};
}

ExportResult exportPart(const session::Session& session, const ExportRequest& request, Progress& progress) {
  checkExtension(request);
  const fs::path& output = request.output;
  ExportResult result;
  const auto files = [&result](FileExportReport report) {
    result.written = report.written;
    result.summary = report.summary();
  };
  switch (request.part) {
    case ExportPart::Poses: {
      const auto report = exportPoses(session, request.pose_set, request.pose_format, output);
      result.written = {output};
      result.warnings = report.warnings;
      result.summary = "wrote " + output.string() + " (" + poseExportFormatName(request.pose_format) + ", " +
                       session::poseSetName(request.pose_set) + "): " + report.summary();
      break;
    }
    case ExportPart::Map: {
      const auto report = exportMap(session, output, request.map, progress);
      result.written = {output};
      result.warnings = report.warnings;
      result.summary = "wrote " + output.string() + ": " + report.summary();
      break;
    }
    case ExportPart::Grid: files(exportGridMap(session, output, request.grid_image)); break;
    case ExportPart::Plan: files(exportPlan(session, output)); break;
    case ExportPart::PlanReport: files(exportPlanReport(session, output)); break;
    case ExportPart::PlanImage: files(exportPlanImage(session, output)); break;
    case ExportPart::RobotPath: files(exportRobotPath(session, output, &result.warnings)); break;
  }
  return result;
}

}  // namespace mapstation::pipeline
