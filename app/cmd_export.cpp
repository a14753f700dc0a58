// `mapstation export`: writes what a session holds in standard formats: a pose set (TUM, KITTI,
// g2o), the merged map (PCD, PLY, LAS, LAZ, KITTI .bin), the grid map (map_server YAML + image) or the plan (CSV,
// its JSON report, a picture, the robot path). Only parses: pipeline::exportPart (session_export.hpp) writes, the
// same call the GUI's Export panel makes.
#include <charconv>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "command.hpp"
#include "flags.hpp"
#include "mapstation/pipeline/console_progress.hpp"
#include "mapstation/pipeline/session_export.hpp"
#include "mapstation/session/session.hpp"

namespace mapstation::app {
namespace {

namespace fs = std::filesystem;

const Command& exportCommand();

using What = pipeline::ExportPart;

struct ExportArgs {
  fs::path session;
  std::optional<What> what;
  std::optional<session::PoseSet> pose_set;
  std::optional<pipeline::PoseExportFormat> format;
  std::optional<double> voxel;
  std::optional<fs::path> output;
  std::optional<std::string> grid_image;  // ".pgm" / ".png"
};

// The flags, writing into `out` (declared once for parsing and the usage text).
Flags exportFlags(ExportArgs& out, std::string& session) {
  const auto setWhat = [&out](What what, const std::string& flag) -> std::string {
    if (out.what) {
      return "give only one of --poses, --map, --grid, --plan, --plan-report, --plan-image, --robot-path (" + flag +
             " is one too many)";
    }
    out.what = what;
    return {};
  };
  const auto setOutput = [&out](const std::string& file) -> std::string {
    if (file.empty()) return "the output file name is empty";
    if (out.output && *out.output != fs::path(file)) {
      return "two output files given ('" + out.output->string() + "', '" + file + "')";
    }
    out.output = file;
    return {};
  };
  // --map, --grid and --plan take the output file either right after them or through -o.
  const auto what = [=](What w, const std::string& flag) {
    return [=](const std::string& file) -> std::string {
      if (std::string problem = setWhat(w, flag); !problem.empty()) return problem;
      return file.empty() ? std::string() : setOutput(file);
    };
  };
  Flags f;
  f.positional("SESSION", &session);
  f.custom("--poses", FlagKind::String, "SET", "initial, odometry, optimized or refined",
           [&out, setWhat](const std::string& v) -> std::string {
             if (std::string problem = setWhat(What::Poses, "--poses"); !problem.empty()) return problem;
             out.pose_set = session::poseSetFromName(v);
             if (!out.pose_set) return "unknown pose set '" + v + "'; use initial, odometry, optimized or refined";
             return {};
           });
  f.custom("--format", FlagKind::String, "FORMAT",
           "tum   (t x y z qx qy qz qw; t = the scan's end time, or its index)\n"
           "kitti (12 numbers a line, one line per scan in scan order)\n"
           "g2o   (VERTEX_SE3:QUAT per scan and the session's edges as EDGE_SE3:QUAT)",
           [&out](const std::string& v) -> std::string {
             out.format = pipeline::poseExportFormatFromName(v);
             if (!out.format) return "unknown format '" + v + "'; use tum, kitti or g2o";
             return {};
           })
      .onlyOnce();
  f.custom("--map", FlagKind::Path, "FILE",
           "every scan moved by its best pose (refined > optimized > odometry >\n"
           "initial) into one cloud, written by the file's extension",
           what(What::Map, "--map"))
      .optionalValue();
  f.number("--voxel", "M", "keep one point per M-metre voxel (the centroid)", [&out](double m) { out.voxel = m; },
           FlagBounds::positive(), "a positive size in metres")
      .onlyOnce();
  f.custom("--grid", FlagKind::Path, "FILE", "the grid map's YAML, with its image copied beside it",
           what(What::Grid, "--grid"))
      .optionalValue();
  f.custom("--grid-image", FlagKind::String, "FORMAT",
           "pgm or png: the grid's image in that format, made from the grid\n"
           "(default: the session's image, copied)",
           [&out](const std::string& v) -> std::string {
             if (v != "pgm" && v != "png") return "unknown grid image format '" + v + "'; use pgm or png";
             out.grid_image = "." + v;
             return {};
           })
      .onlyOnce();
  f.custom("--plan", FlagKind::Path, "FILE", "the coverage plan's CSV", what(What::Plan, "--plan")).optionalValue();
  f.custom("--plan-report", FlagKind::Path, "FILE", "the coverage plan's JSON report",
           what(What::PlanReport, "--plan-report"))
      .optionalValue();
  f.custom("--plan-image", FlagKind::Path, "FILE", "a PNG of the grid map with the plan's path",
           what(What::PlanImage, "--plan-image"))
      .optionalValue();
  f.custom("--robot-path", FlagKind::Path, "FILE",
           "the plan for a robot: FILE.yaml like a nav_msgs/Path or FILE.csv as\n"
           "x,y,yaw,speed,t (speeds of the time model the plan was made with)",
           what(What::RobotPath, "--robot-path"))
      .optionalValue();
  f.custom("-o", FlagKind::Path, "FILE", "the output file (or give it right after --map, --grid or --plan)", setOutput)
      .alias("--output")
      .allowEmpty();
  return f;
}

std::string exportUsage() {
  ExportArgs unused;
  std::string session;
  return "usage: mapstation export SESSION --poses SET --format FORMAT -o FILE\n"
         "       mapstation export SESSION --map [FILE.pcd|.ply|.las|.laz|.bin] [--voxel M] [-o FILE]\n"
         "       mapstation export SESSION --grid [FILE.yaml] [--grid-image pgm|png] [-o FILE]\n"
         "       mapstation export SESSION --plan [FILE.csv] [-o FILE]\n"
         "       mapstation export SESSION --plan-report [FILE.json] | --plan-image [FILE.png] [-o FILE]\n"
         "       mapstation export SESSION --robot-path [FILE.yaml|.csv] [-o FILE]\n"
         "\n" +
         exportFlags(unused, session).help();
}

// Returns the usage problem, empty when the arguments are fine.
std::string parseArgs(const std::vector<std::string>& args, ExportArgs& out) {
  std::string session;
  if (std::string problem = exportFlags(out, session).parse(args); !problem.empty()) return problem;
  const bool have_session = !session.empty();
  out.session = session;
  if (!have_session) return "missing SESSION (a session folder or its session.json)";
  if (!out.what) return "say what to export: --poses, --map, --grid, --plan, --plan-report, --plan-image or --robot-path";
  if (!out.output) return "missing the output file (-o FILE)";
  if (*out.what == What::Poses && !out.format) return "--poses needs --format tum, kitti or g2o";
  if (*out.what != What::Poses && out.format) return "--format applies to --poses only";
  if (*out.what != What::Map && out.voxel) return "--voxel applies to --map only";
  if (*out.what != What::Grid && out.grid_image) return "--grid-image applies to --grid only";
  return {};
}

int runExport(const std::vector<std::string>& args) {
  ExportArgs parsed;
  if (const std::string problem = parseArgs(args, parsed); !problem.empty()) {
    return usageError(exportCommand(), problem);
  }
  const session::Session session = session::loadSession(parsed.session);
  pipeline::ExportRequest request;
  request.part = *parsed.what;
  request.output = *parsed.output;
  if (parsed.pose_set) request.pose_set = *parsed.pose_set;
  if (parsed.format) request.pose_format = *parsed.format;
  request.map.voxel_size = parsed.voxel.value_or(0.0);
  request.grid_image = parsed.grid_image.value_or("");
  // The map reads every scan: its progress goes to stderr as a step's would.
  const bool map = request.part == What::Map;
  pipeline::ConsoleProgress progress(std::cerr, pipeline::ConsoleProgressOptions::forStderr());
  const auto started = std::chrono::steady_clock::now();
  const auto seconds = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count(); };
  if (map) progress.stepStarted("map", 0, 1);
  pipeline::ExportResult result;
  try {
    result = pipeline::exportPart(session, request, progress);
  } catch (...) {
    if (map) progress.stepFinished("map", pipeline::StepStatus::Failed, seconds());
    throw;
  }
  if (map) progress.stepFinished("map", pipeline::StepStatus::Succeeded, seconds());
  for (const auto& w : result.warnings) std::cerr << "mapstation export: warning: " << w << "\n";
  std::cout << result.summary << "\n";
  return 0;
}

const Command& exportCommand() {
  static const Command command{"export", "write a session's poses, merged map, grid map or plan in standard formats",
                               exportUsage(), runExport};
  return command;
}

[[maybe_unused]] const bool registered = registerCommand(exportCommand());

}  // namespace
}  // namespace mapstation::app
