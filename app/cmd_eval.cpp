// `mapstation eval`: scores an estimated trajectory against ground truth (ATE, RPE, KITTI drift).
// Only flag parsing lives here; the metrics are core/evaluation, the readers core/io.
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "command.hpp"
#include "flags.hpp"
#include "mapstation/evaluation/evaluation_report.hpp"
#include "mapstation/evaluation/evaluation_error.hpp"
#include "mapstation/evaluation/trajectory_evaluation.hpp"
#include "mapstation/io/atomic_file.hpp"
#include "mapstation/io/trajectory_io.hpp"

namespace mapstation::app {
namespace {

const char* const kSynopsis =
    "usage: mapstation eval --gt GT --est EST [--format tum|kitti] [--align se3|sim3|none]\n"
    "                       [--delta 10] [--delta-unit m|frames] [--max-dt 0.01] [--json FILE]\n"
    "\n"
    "Scores the estimated trajectory EST against the ground truth GT.\n";
const char* const kFooter =
    "\n"
    "Prints ATE (evo_ape -a translation), RPE (evo_rpe, pairs on the GT path) and the KITTI devkit\n"
    "drift (t_rel %, r_rel deg/100m over 100..800 m segments, when GT is long enough).\n"
    "Exit codes: 0 done, 1 unreadable or incomparable input, 2 bad usage.";

const Command& evalCommand();

struct EvalArguments {
  std::string gt, est, json;
  std::optional<io::TrajectoryFormat> format;
  evaluation::EvaluationOptions options;
};

// The flags, writing into `out` (declared once for parsing and the usage text).
Flags evalFlags(EvalArguments& out) {
  Flags f;
  f.path("--gt", "GT", "the ground-truth trajectory; the format is detected from the first data line", &out.gt);
  f.path("--est", "EST", "the estimated trajectory, likewise", &out.est);
  f.choice("--format", "NAME",
           "force the format of both files (tum, kitti, hdmapping-lio, balm)\n"
           "KITTI files are paired by line index (counts must match), others by\n"
           "timestamp (nearest within --max-dt seconds, default 0.01, like evo)",
           "tum, kitti, hdmapping-lio, balm", io::trajectoryFormatFromName, &out.format, "format");
  f.choice("--align", "MODE",
           "alignment of EST onto GT before the metrics (Umeyama), default se3;\n"
           "sim3 also fits the scale (monocular), none compares as given",
           "se3, sim3, none", evaluation::alignmentModeFromName, &out.options.alignment, "alignment");
  f.number("--delta", "D", "RPE pair distance, default 10, in --delta-unit", &out.options.rpe.delta);
  f.custom("--delta-unit", FlagKind::String, "UNIT", "m or frames (default m)",
           [&out](const std::string& v) -> std::string {
             if (v == "m") {
               out.options.rpe.unit = evaluation::DeltaUnit::Metres;
             } else if (v == "frames" || v == "f") {
               out.options.rpe.unit = evaluation::DeltaUnit::Frames;
             } else {
               return "unknown delta unit '" + v + "' (m, frames)";
             }
             return {};
           });
  f.number("--max-dt", "S", "timestamp pairing tolerance in seconds, default 0.01",
           &out.options.association.max_time_difference_s);
  f.path("--json", "FILE", "also write the numbers as JSON (ate_rmse_m, rpe, kitti, ...)", &out.json);
  return f;
}

std::string evalUsage() {
  EvalArguments unused;
  return kSynopsis + evalFlags(unused).help() + "\n" + kFooter;
}

// Returns an error message for bad usage, empty on success.
std::string parseArguments(const std::vector<std::string>& args, EvalArguments& out) {
  if (std::string problem = evalFlags(out).parse(args); !problem.empty()) return problem;
  if (out.gt.empty()) return "--gt is required";
  if (out.est.empty()) return "--est is required";
  if (const std::string problem = out.options.validate(); !problem.empty()) return problem;
  return {};
}

int runEval(const std::vector<std::string>& args) {
  EvalArguments a;
  if (const std::string problem = parseArguments(args, a); !problem.empty()) {
    return usageError(evalCommand(), problem);
  }
  const io::TrajectoryFormat gt_format = a.format ? *a.format : io::detectTrajectoryFormat(a.gt);
  const io::TrajectoryFormat est_format = a.format ? *a.format : io::detectTrajectoryFormat(a.est);
  const bool gt_kitti = gt_format == io::TrajectoryFormat::Kitti;
  const bool est_kitti = est_format == io::TrajectoryFormat::Kitti;
  if (gt_kitti != est_kitti) {
    std::cerr << "mapstation eval: error: " << (gt_kitti ? a.gt : a.est)
              << " is KITTI (no timestamps) but " << (gt_kitti ? a.est : a.gt) << " is "
              << io::trajectoryFormatName(gt_kitti ? est_format : gt_format)
              << ": KITTI pairs by line index, so both files must be KITTI\n";
    return 1;
  }
  // KITTI lines carry no time (the reader numbers them), so they can only be paired by index.
  a.options.association.method =
      gt_kitti ? evaluation::AssociationMethod::ByIndex : evaluation::AssociationMethod::ByTimestamp;

  const geometry::Trajectory gt = io::readTrajectory(a.gt, gt_format);
  const geometry::Trajectory est = io::readTrajectory(a.est, est_format);
  evaluation::EvaluationResult result;
  try {
    result = evaluation::evaluateTrajectory(gt, est, a.options);
  } catch (const evaluation::EvaluationError& e) {
    // The library speaks of "reference" and "estimate"; the user knows them by file name.
    std::cerr << "mapstation eval: error: --gt " << a.gt << ", --est " << a.est << ": " << e.what() << "\n";
    return 1;
  }

  std::cout << "reference    " << a.gt << " (" << io::trajectoryFormatName(gt_format) << ", "
            << gt.size() << " poses)\n"
            << "estimate     " << a.est << " (" << io::trajectoryFormatName(est_format) << ", "
            << est.size() << " poses)\n"
            << evaluation::formatEvaluationTable(result);
  if (!a.json.empty()) {
    io::writeFileAtomically(a.json, evaluation::evaluationJson(result));
    std::cout << "\nwrote " << a.json << "\n";
  }
  return 0;
}

const Command& evalCommand() {
  static const Command command{"eval", "score a trajectory against ground truth (ATE, RPE, KITTI drift)",
                               evalUsage(), runEval};
  return command;
}

const bool registered = registerCommand(evalCommand());

}  // namespace
}  // namespace mapstation::app
