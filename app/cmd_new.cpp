// `mapstation new`: creates a session folder from scan files, a robot recording or an HDMapping
// session (flags -> NewSessionOptions / BagSessionOptions).
#include <chrono>
#include <charconv>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <stdexcept>

#include "command.hpp"
#include "flags.hpp"
#include "mapstation/io/error.hpp"
#include "mapstation/pipeline/console_progress.hpp"
#include "mapstation/session/bag_session.hpp"
#include "mapstation/session/hdmapping.hpp"
#include "mapstation/session/new_session.hpp"

namespace mapstation::app {
namespace {

const char* const kSynopsis =
    "usage: mapstation new SESSION_DIR --bag FILE [--lidar-topic T] [--imu-topic T | --no-imu] [--force]\n"
    "       mapstation new SESSION_DIR --hdmapping FILE.mjs [--force]\n"
    "       mapstation new SESSION_DIR --scans 'DIR/*.pcd' [--imu FILE]\n"
    "                      [--poses FILE [--first-pose N | --pose-index-from-name]]\n"
    "                      [--trajectory FILE --timestamps FILE] [--timestamps FILE]\n"
    "                      [--odometry FILE | --odometry-trajectory FILE --timestamps FILE]\n"
    "                      [--drift-translation-per-metre F ...] [--force]\n"
    "\n"
    "Creates SESSION_DIR/session.json. The scans are referenced by paths relative to the session\n"
    "folder, not copied. An odometry from another tool (FAST-LIO2, GLIM, HDMapping, ...) becomes\n"
    "the odometry pose set and a chain of odometry edges, weighted by a drift model, so that\n"
    "`--batch SESSION --steps loops,posegraph,refine` can run without the odometry step.\n"
    "\n"
    "--bag reads a ROS 1 bag (.bag) or a ROS 2 bag (.db3, .mcap or its folder): one scan per LiDAR\n"
    "message (sensor_msgs/PointCloud2 or Livox CustomMsg), written as SESSION_DIR/scans/NNNNNN.pcd\n"
    "in stamp order with per-point time from the scan start, and the sensor_msgs/Imu messages as\n"
    "SESSION_DIR/imu.csv. Without --lidar-topic / --imu-topic the bag's only topic of that type is\n"
    "used (no IMU topic: a session without IMU). --hdmapping imports an HDMapping session (.mjs):\n"
    "its scans (LAZ/LAS, referenced where they are), poses and manual loop closures.\n"
    "\n";

// Where the scans come from when not --scans.
struct SourceArgs {
  std::filesystem::path bag, hdmapping;
  std::string lidar_topic, imu_topic;
  bool no_imu = false;
};

std::string shortNumber(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", v);
  return text;
}

// The flags, writing into `options` and `positional` (declared once for parsing and the usage text).
Flags newFlags(session::NewSessionOptions& options, SourceArgs& source, std::vector<std::string>& positional) {
  Flags f;
  f.positionals(&positional);
  f.path("--bag", "FILE", "a ROS 1 bag (.bag) or ROS 2 bag (.db3, .mcap, or the bag's folder)", &source.bag)
      .onlyOnce()
      .allowEmpty();
  f.text("--lidar-topic", "T", "the LiDAR topic of --bag (PointCloud2 or Livox CustomMsg)", &source.lidar_topic)
      .onlyOnce();
  f.text("--imu-topic", "T", "the IMU topic of --bag (sensor_msgs/Imu)", &source.imu_topic).onlyOnce();
  f.toggle("--no-imu", "with --bag: a session without IMU even when the bag has an IMU topic", &source.no_imu);
  f.path("--hdmapping", "FILE.mjs", "an HDMapping session file (scans, poses, loop closures)", &source.hdmapping)
      .onlyOnce()
      .allowEmpty();
  f.text("--scans", "PATTERN",
         "quoted glob ('DIR/*.pcd', wildcards in the file name only), a folder or\n"
         "one file; .pcd .ply .las .laz .bin, sorted in natural order (scan9 before scan10)",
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
  f.toggle("--force",
           "replace an existing session.json (the old one is kept as session.json.bak);\n"
           "with --bag also its scans/ folder and imu.csv, which are not kept",
           &options.force);
  return f;
}

std::string newUsage() {
  session::NewSessionOptions unused;
  SourceArgs source;
  std::vector<std::string> positional;
  return kSynopsis + newFlags(unused, source, positional).help();
}

// The --scans options that have no meaning with --bag / --hdmapping, by flag name.
std::string scanOnlyFlagGiven(const session::NewSessionOptions& o) {
  if (!o.imu.empty()) return "--imu";
  if (!o.poses.empty()) return "--poses";
  if (!o.trajectory.empty()) return "--trajectory";
  if (!o.timestamps.empty()) return "--timestamps";
  if (!o.odometry.empty()) return "--odometry";
  if (!o.odometry_trajectory.empty()) return "--odometry-trajectory";
  if (o.pose_matching.first_pose) return "--first-pose";
  if (o.pose_matching.pose_index_from_name) return "--pose-index-from-name";
  return "";
}

int runFromBag(const session::NewSessionOptions& parsed, const SourceArgs& source) {
  session::BagSessionOptions options;
  options.session_dir = parsed.session_dir;
  options.bag = source.bag;
  options.lidar_topic = source.lidar_topic;
  options.imu_topic = source.imu_topic;
  options.no_imu = source.no_imu;
  options.force = parsed.force;
  pipeline::ConsoleProgress progress(std::cerr, pipeline::ConsoleProgressOptions::forStderr());
  const auto started = std::chrono::steady_clock::now();
  const auto seconds = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count(); };
  // The console line appears with the first report ("[1/1] bag ...").
  struct FirstReportStarts : common::Progress {
    explicit FirstReportStarts(pipeline::ConsoleProgress& console) : console(console) {}
    void report(double fraction, const std::string& text) override {
      if (!began) console.stepStarted("bag", 0, 1);
      began = true;
      console.report(fraction, text);
    }
    pipeline::ConsoleProgress& console;
    bool began = false;
  } reporter(progress);
  const bool& began = reporter.began;
  options.progress = &reporter;
  try {
    const session::BagSessionResult result = session::createSessionFromBag(options);
    if (began) progress.stepFinished("bag", pipeline::StepStatus::Succeeded, seconds());
    for (const auto& w : result.warnings) std::cerr << "mapstation new: warning: " << options.bag.string() << ": " << w << "\n";
    std::cout << result.summary();
    return 0;
  } catch (const io::IoError& e) {
    if (began) progress.stepFinished("bag", pipeline::StepStatus::Failed, seconds());
    std::cerr << "mapstation new: " << e.what() << "\n";
    return 1;
  }
}

int runFromHdmapping(const session::NewSessionOptions& parsed, const SourceArgs& source) {
  try {
    std::error_code ec;
    const bool existed = std::filesystem::exists(parsed.session_dir / session::kSessionFileName, ec);
    const session::Session s = session::createSessionFromHdmapping(source.hdmapping, parsed.session_dir, parsed.force);
    std::size_t optimized = 0;
    for (const auto& scan : s.scans) optimized += scan.optimized.has_value();
    std::cout << (existed ? "replaced " : "created ") << (s.folder / session::kSessionFileName).string() << "\n"
              << "  scans: " << s.scans.size() << " from " << source.hdmapping.string() << "\n"
              << "  initial poses: " << s.scans.size() << ", optimized poses: " << optimized << "\n"
              << "  loop closures: " << s.loop_closures.size() << " (manual, accepted)\n";
    return 0;
  } catch (const io::IoError& e) {
    std::cerr << "mapstation new: " << e.what() << "\n";
    return 1;
  }
}

const Command kCommand{
    "new",
    "create a session from scan files (+ IMU, poses, odometry), a ROS bag or an HDMapping .mjs",
    newUsage(),
    [](const std::vector<std::string>& args) -> int {
      session::NewSessionOptions options;
      SourceArgs source;
      std::vector<std::string> positional;
      if (const std::string problem = newFlags(options, source, positional).parse(args); !problem.empty()) {
        return usageError(kCommand, problem);
      }
      if (positional.size() != 1) return usageError(kCommand, "expected one SESSION_DIR");
      options.session_dir = positional.front();
      const int sources = !options.scans.empty() + !source.bag.empty() + !source.hdmapping.empty();
      if (sources == 0) return usageError(kCommand, "give the scans: --scans, --bag or --hdmapping");
      if (sources > 1) return usageError(kCommand, "give only one of --scans, --bag and --hdmapping");
      if (!source.imu_topic.empty() && source.no_imu) return usageError(kCommand, "give --imu-topic or --no-imu, not both");
      if (source.bag.empty() && source.no_imu) return usageError(kCommand, "--no-imu applies to --bag only");
      if (source.bag.empty() && (!source.lidar_topic.empty() || !source.imu_topic.empty())) {
        return usageError(kCommand, std::string(source.lidar_topic.empty() ? "--imu-topic" : "--lidar-topic") +
                                        " applies to --bag only");
      }
      if (options.scans.empty()) {  // --bag or --hdmapping
        if (const std::string flag = scanOnlyFlagGiven(options); !flag.empty()) {
          return usageError(kCommand, flag + " applies to --scans only");
        }
        return source.bag.empty() ? runFromHdmapping(options, source) : runFromBag(options, source);
      }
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
