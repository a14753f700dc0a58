// `mapstation new`: creates a session folder from scan files (flags -> NewSessionOptions).
#include <charconv>
#include <iostream>
#include <stdexcept>

#include "command.hpp"
#include "mapstation/io/error.hpp"
#include "mapstation/session/new_session.hpp"

namespace mapstation::app {
namespace {

const char* const kUsage =
    "usage: mapstation new SESSION_DIR --scans 'DIR/*.pcd' [--imu FILE]\n"
    "                      [--poses FILE [--first-pose N | --pose-index-from-name]]\n"
    "                      [--trajectory FILE --timestamps FILE] [--timestamps FILE] [--force]\n"
    "\n"
    "Creates SESSION_DIR/session.json. The scans are referenced by paths relative to the session\n"
    "folder, not copied.\n"
    "\n"
    "  --scans PATTERN   quoted glob ('DIR/*.pcd', wildcards in the file name only), a folder or\n"
    "                    one file; .pcd .ply .las .bin, sorted in natural order (scan9 before scan10)\n"
    "  --imu FILE        IMU stream (HDMapping CSV or 't ax ay az wx wy wz'), checked, copied as imu.csv\n"
    "  --poses FILE      initial poses, one per scan: .reg/.mri/.mrp (paired by file name), or a\n"
    "                    TUM / KITTI / HDMapping LIO / BALM alidarPose.csv list (paired in order;\n"
    "                    the counts must match unless a rule below is given)\n"
    "  --first-pose N    scan i takes pose N + i of the --poses list (0-based)\n"
    "  --pose-index-from-name\n"
    "                    scan 'full30.pcd' takes pose 30: the last number in the file name is the\n"
    "                    0-based pose index (BALM: pose k <-> full{k}.pcd)\n"
    "  --trajectory FILE timestamped trajectory (TUM, HDMapping LIO, BALM) interpolated at the scan\n"
    "                    times given by --timestamps\n"
    "  --timestamps FILE one time (seconds) per scan, one a line; sets the scans' times\n"
    "  --force           replace an existing session.json (the old one is kept as session.json.bak)";

const Command kCommand{
    "new",
    "create a session from scan files (+ IMU, initial poses)",
    kUsage,
    [](const std::vector<std::string>& args) -> int {
      session::NewSessionOptions options;
      std::vector<std::string> positional;
      for (std::size_t i = 0; i < args.size(); ++i) {
        const std::string& a = args[i];
        auto value = [&]() -> const std::string* { return i + 1 < args.size() ? &args[++i] : nullptr; };
        if (a == "--scans" || a == "--imu" || a == "--poses" || a == "--trajectory" || a == "--timestamps" ||
            a == "--first-pose") {
          const std::string* v = value();
          if (!v) return usageError(kCommand, a + " needs a value");
          if (a == "--scans") options.scans = *v;
          else if (a == "--imu") options.imu = *v;
          else if (a == "--poses") options.poses = *v;
          else if (a == "--trajectory") options.trajectory = *v;
          else if (a == "--timestamps") options.timestamps = *v;
          else {
            std::size_t n = 0;
            const auto [ptr, ec] = std::from_chars(v->data(), v->data() + v->size(), n);
            if (ec != std::errc() || ptr != v->data() + v->size()) {
              return usageError(kCommand, "--first-pose needs a pose index (0, 1, ...), got '" + *v + "'");
            }
            options.pose_matching.first_pose = n;
          }
        } else if (a == "--pose-index-from-name") {
          options.pose_matching.pose_index_from_name = true;
        } else if (a == "--force") {
          options.force = true;
        } else if (!a.empty() && a[0] == '-') {
          return usageError(kCommand, "unknown option '" + a + "'");
        } else {
          positional.push_back(a);
        }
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
