// `mapstation export`: writes what a session holds in standard formats: a pose set (TUM, KITTI,
// g2o), the merged map (PCD, PLY, LAS), the grid map (map_server YAML + image) or the plan (CSV).
#include <charconv>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "command.hpp"
#include "mapstation/pipeline/console_progress.hpp"
#include "mapstation/pipeline/map_export.hpp"
#include "mapstation/pipeline/pose_export.hpp"
#include "mapstation/pipeline/session_file_export.hpp"
#include "mapstation/session/session.hpp"

namespace mapstation::app {
namespace {

namespace fs = std::filesystem;

const Command& exportCommand();

enum class What { Poses, Map, Grid, Plan };

struct ExportArgs {
  fs::path session;
  std::optional<What> what;
  std::optional<session::PoseSet> pose_set;
  std::optional<pipeline::PoseExportFormat> format;
  std::optional<double> voxel;
  std::optional<fs::path> output;
};

// Returns the usage problem, empty when the arguments are fine.
std::string parseArgs(const std::vector<std::string>& args, ExportArgs& out) {
  bool have_session = false;
  const auto setWhat = [&](What what, const std::string& flag) -> std::string {
    if (out.what) return "give only one of --poses, --map, --grid, --plan (" + flag + " is one too many)";
    out.what = what;
    return {};
  };
  const auto setOutput = [&](const std::string& file) -> std::string {
    if (file.empty()) return "the output file name is empty";
    if (out.output && *out.output != fs::path(file)) {
      return "two output files given ('" + out.output->string() + "', '" + file + "')";
    }
    out.output = file;
    return {};
  };
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& arg = args[i];
    const bool has_next = i + 1 < args.size();
    // --map, --grid and --plan take the output file either right after them or through -o.
    const bool next_is_value = has_next && !args[i + 1].empty() && args[i + 1][0] != '-';
    std::string problem;
    if (arg == "--poses") {
      if (!has_next) return "--poses needs a pose set: initial, odometry, optimized or refined";
      problem = setWhat(What::Poses, arg);
      out.pose_set = session::poseSetFromName(args[++i]);
      if (problem.empty() && !out.pose_set) {
        problem = "unknown pose set '" + args[i] + "'; use initial, odometry, optimized or refined";
      }
    } else if (arg == "--format") {
      if (!has_next) return "--format needs tum, kitti or g2o";
      if (out.format) return "--format is given twice";
      out.format = pipeline::poseExportFormatFromName(args[++i]);
      if (!out.format) problem = "unknown format '" + args[i] + "'; use tum, kitti or g2o";
    } else if (arg == "--map" || arg == "--grid" || arg == "--plan") {
      problem = setWhat(arg == "--map" ? What::Map : arg == "--grid" ? What::Grid : What::Plan, arg);
      if (problem.empty() && next_is_value) problem = setOutput(args[++i]);
    } else if (arg == "--voxel") {
      if (!has_next) return "--voxel needs a size in metres";
      if (out.voxel) return "--voxel is given twice";
      out.voxel = parseNumber(args[++i]);
      if (!out.voxel || *out.voxel <= 0.0) problem = "--voxel needs a positive size in metres, got '" + args[i] + "'";
    } else if (arg == "-o" || arg == "--output") {
      if (!has_next) return arg + " needs a file name";
      problem = setOutput(args[++i]);
    } else if (!arg.empty() && arg[0] == '-') {
      problem = "unknown option '" + arg + "'";
    } else {
      if (have_session) return "more than one SESSION given ('" + out.session.string() + "', '" + arg + "')";
      out.session = arg;
      have_session = true;
    }
    if (!problem.empty()) return problem;
  }
  if (!have_session) return "missing SESSION (a session folder or its session.json)";
  if (!out.what) return "say what to export: --poses, --map, --grid or --plan";
  if (!out.output) return "missing the output file (-o FILE)";
  if (*out.what == What::Poses && !out.format) return "--poses needs --format tum, kitti or g2o";
  if (*out.what != What::Poses && out.format) return "--format applies to --poses only";
  if (*out.what != What::Map && out.voxel) return "--voxel applies to --map only";
  return {};
}

int runExport(const std::vector<std::string>& args) {
  ExportArgs parsed;
  if (const std::string problem = parseArgs(args, parsed); !problem.empty()) {
    return usageError(exportCommand(), problem);
  }
  const session::Session session = session::loadSession(parsed.session);
  const fs::path& output = *parsed.output;
  switch (*parsed.what) {
    case What::Poses: {
      const auto report = pipeline::exportPoses(session, *parsed.pose_set, *parsed.format, output);
      for (const auto& w : report.warnings) std::cerr << "mapstation export: warning: " << w << "\n";
      std::cout << "wrote " << output.string() << " (" << pipeline::poseExportFormatName(*parsed.format) << ", "
                << session::poseSetName(*parsed.pose_set) << "): " << report.summary() << "\n";
      break;
    }
    case What::Map: {
      pipeline::MapExportOptions options;
      options.voxel_size = parsed.voxel.value_or(0.0);
      pipeline::ConsoleProgress progress(std::cerr, pipeline::ConsoleProgressOptions::forStderr());
      const auto started = std::chrono::steady_clock::now();
      const auto seconds = [&] {
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
      };
      progress.stepStarted("map", 0, 1);
      pipeline::MapExportReport report;
      try {
        report = pipeline::exportMap(session, output, options, progress);
      } catch (...) {
        progress.stepFinished("map", pipeline::StepStatus::Failed, seconds());
        throw;
      }
      progress.stepFinished("map", pipeline::StepStatus::Succeeded, seconds());
      for (const auto& w : report.warnings) std::cerr << "mapstation export: warning: " << w << "\n";
      std::cout << "wrote " << output.string() << ": " << report.summary() << "\n";
      break;
    }
    case What::Grid:
      std::cout << pipeline::exportGridMap(session, output).summary() << "\n";
      break;
    case What::Plan:
      std::cout << pipeline::exportPlan(session, output).summary() << "\n";
      break;
  }
  return 0;
}

const Command& exportCommand() {
  static const Command command{
      "export",
      "write a session's poses, merged map, grid map or plan in standard formats",
      "usage: mapstation export SESSION --poses SET --format FORMAT -o FILE\n"
      "       mapstation export SESSION --map [FILE.pcd|.ply|.las] [--voxel M] [-o FILE]\n"
      "       mapstation export SESSION --grid [FILE.yaml] [-o FILE]\n"
      "       mapstation export SESSION --plan [FILE.csv] [-o FILE]\n"
      "\n"
      "  --poses SET      initial, odometry, optimized or refined\n"
      "  --format FORMAT  tum   (t x y z qx qy qz qw; t = the scan's end time, or its index)\n"
      "                   kitti (12 numbers a line, one line per scan in scan order)\n"
      "                   g2o   (VERTEX_SE3:QUAT per scan and the session's edges as EDGE_SE3:QUAT)\n"
      "  --map            every scan moved by its best pose (refined > optimized > odometry >\n"
      "                   initial) into one cloud, written by the file's extension\n"
      "  --voxel M        keep one point per M-metre voxel (the centroid)\n"
      "  --grid           the grid map's YAML, with its image copied beside it\n"
      "  --plan           the coverage plan's CSV\n"
      "  -o FILE          the output file (or give it right after --map, --grid or --plan)",
      runExport};
  return command;
}

[[maybe_unused]] const bool registered = registerCommand(exportCommand());

}  // namespace
}  // namespace mapstation::app
