// `mapstation new`: creates a session folder from scan files (flags -> NewSessionOptions).
#include <charconv>
#include <cstdio>
#include <iostream>
#include <stdexcept>

#include "command.hpp"
#include "flags.hpp"
#include "mapstation/io/error.hpp"
#include "mapstation/session/new_session.hpp"

namespace mapstation::app {
namespace {

const char* const kSynopsis =
    "usage: mapstation new SESSION_DIR --scans 'DIR/*.pcd' [--imu FILE]\n"
    "                      [--poses FILE [--first-pose N | --pose-index-from-name]]\n"
    "                      [--trajectory FILE --timestamps FILE] [--timestamps FILE]\n"
    "                      [--odometry FILE | --odometry-trajectory FILE --timestamps FILE]\n"
    "                      [--drift-translation-per-metre F ...] [--force]\n"
    "\n"
    "Creates SESSION_DIR/session.json. The scans are referenced by paths relative to the session\n"
    "folder, not copied. An odometry from another tool (FAST-LIO2, GLIM, HDMapping, ...) becomes\n"
    "the odometry pose set and a chain of odometry edges, weighted by a drift model, so that\n"
    "`--batch SESSION --steps loops,posegraph,refine` can run without the odometry step.\n"
    "\n";

std::string shortNumber(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", v);
  return text;
}

// The flags, writing into `options` and `positional` (declared once for parsing and the usage text).
Flags newFlags(session::NewSessionOptions& options, std::vector<std::string>& positional) {
  Flags f;
  f.positionals(&positional);
  f.text("--scans", "PATTERN",
         "quoted glob ('DIR/*.pcd', wildcards in the file name only), a folder or\n"
         "one file; .pcd .ply .las .bin, sorted in natural order (scan9 before scan10)",
         &options.scans)
      .allowEmpty();
  f.path("--imu", "FILE",
         "IMU stream (HDMapping CSV or 't ax ay az wx wy wz'), checked, copied as imu.csv", &options.imu)
      .allowEmpty();
  f.path("--poses", "FILE",
         "initial poses, one per scan: .reg/.mri/.mrp (paired by file name), or a\n"
         "TUM / KITTI / HDMapping LIO / BALM alidarPose.csv list (paired in order;\n"
         "the counts must match unless a rule below is given)",
         &options.poses)
      .allowEmpty();
  f.integer<std::size_t>("--first-pose", "N", "scan i takes pose N + i of the --poses / --odometry list (0-based)",
                         [&options](std::size_t n) { options.pose_matching.first_pose = n; }, {},
                         "a pose index (0, 1, ...)");
  f.toggle("--pose-index-from-name",
           "scan 'full30.pcd' takes pose 30: the last number in the file name is the\n"
           "0-based pose index (BALM: pose k <-> full{k}.pcd)",
           &options.pose_matching.pose_index_from_name);
  f.path("--trajectory", "FILE",
         "timestamped trajectory (TUM, HDMapping LIO, BALM) interpolated at the scan\n"
         "times given by --timestamps",
         &options.trajectory)
      .allowEmpty();
  f.path("--timestamps", "FILE", "one time (seconds) per scan, one a line; sets the scans' times",
         &options.timestamps)
      .allowEmpty();
  f.path("--odometry", "FILE",
         "odometry poses, one per scan, in any --poses format and paired the same way\n"
         "(--first-pose / --pose-index-from-name apply to it too); becomes the odometry\n"
         "pose set and one odometry edge between consecutive scans",
         &options.odometry)
      .allowEmpty();
  f.path("--odometry-trajectory", "FILE",
         "timestamped odometry (TUM, HDMapping LIO, BALM) interpolated at the scan times\n"
         "given by --timestamps, like --trajectory; then as --odometry",
         &options.odometry_trajectory)
      .allowEmpty();
  const auto drift = [&f](const char* name, const char* value_name, const std::string& help, double* target) {
    f.number(name, value_name, help, target, FlagBounds::atLeast(0.0), "a number >= 0");
  };
  session::OdometryDriftModel defaults;
  drift("--drift-translation-per-metre", "F",
        "odometry edge sigma: metres of translation error per metre travelled\n(default " +
            shortNumber(defaults.translation_per_metre) + ", i.e. 1 % of the distance)",
        &options.drift.translation_per_metre);
  drift("--drift-rotation-per-metre", "RAD",
        "radians of rotation error per metre travelled (default " +
            shortNumber(defaults.rotation_per_metre) + ")",
        &options.drift.rotation_per_metre);
  drift("--drift-rotation-per-radian", "F",
        "radians of rotation error per radian turned (default " +
            shortNumber(defaults.rotation_per_radian) + ")",
        &options.drift.rotation_per_radian);
  drift("--drift-translation-floor", "M",
        "smallest translation sigma of an edge, metres (default " +
            shortNumber(defaults.translation_floor) + "; must be > 0)",
        &options.drift.translation_floor);
  drift("--drift-rotation-floor", "RAD",
        "smallest rotation sigma of an edge, radians (default " +
            shortNumber(defaults.rotation_floor) + "; must be > 0)",
        &options.drift.rotation_floor);
  f.toggle("--force", "replace an existing session.json (the old one is kept as session.json.bak)", &options.force);
  return f;
}

std::string newUsage() {
  session::NewSessionOptions unused;
  std::vector<std::string> positional;
  return kSynopsis + newFlags(unused, positional).help();
}

const Command kCommand{
    "new",
    "create a session from scan files (+ IMU, initial poses, odometry)",
    newUsage(),
    [](const std::vector<std::string>& args) -> int {
      session::NewSessionOptions options;
      std::vector<std::string> positional;
      if (const std::string problem = newFlags(options, positional).parse(args); !problem.empty()) {
        return usageError(kCommand, problem);
      }
      if (positional.size() != 1) return usageError(kCommand, "expected one SESSION_DIR");
      options.session_dir = positional.front();
      if (options.scans.empty()) return usageError(kCommand, "--scans is required");
      if (const std::string problem = options.validate(); !problem.empty()) return usageError(kCommand, problem);
      try {
        const session::NewSessionResult result = session::createNewSession(options);
        std::cout << result.summary();
        return 0;
      } catch (const io::IoError& e) {
        std::cerr << "mapstation new: " << e.what() << "\n";
        return 1;
      }
    }};

const bool registered = registerCommand(kCommand);

}  // namespace
}  // namespace mapstation::app
