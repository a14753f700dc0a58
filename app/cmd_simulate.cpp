// `mapstation simulate`: writes a simulated mapping session with ground truth (flags ->
// SimulationOptions; the work is core/simulation's simulateSession).
#include <charconv>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <stdexcept>

#include "command.hpp"
#include "flags.hpp"
#include "mapstation/io/error.hpp"
#include "mapstation/simulation/session_simulator.hpp"

namespace mapstation::app {
namespace {

// One line per tenth of the scans on stderr ("  40% of the scans").
class TenPercentSteps : public common::Progress {
 public:
  void report(double fraction, const std::string&) override {
    const int percent = static_cast<int>(fraction * 100.0);
    if (percent / 10 != last_percent_ / 10) {
      std::cerr << "  " << percent << "% of the scans\n";
      last_percent_ = percent;
    }
  }

 private:
  int last_percent_ = -1;
};

const char* const kSynopsis =
    "usage: mapstation simulate --out DIR [--scenario garage|warehouse|FILE.json] [--duration 60]\n"
    "                           [--sensor avia|mid360|spinning32] [--imu-rate 200] [--seed N]\n"
    "                           [--no-imu] [--format pcd|las] [--threads N] [--assets DIR] [--force]\n"
    "                           [--drifted-odometry [--drift-scale 1]]\n"
    "\n"
    "Simulates a LiDAR + IMU mapping session in a built-in world and writes it as a session folder:\n"
    "session.json, scans/scan_NNNNNN.pcd (sensor frame, per-point time from the scan start; LAS:\n"
    "absolute gps_time), imu.csv, and the ground truth under ground_truth/ (trajectory.tum at the\n"
    "IMU rate, scan_poses.tum at each scan end; LiDAR frame). session.json holds no pose.\n"
    "--drifted-odometry also writes ground_truth/drifted_odometry.tum, the scan poses made to drift\n"
    "(not ground truth), for `mapstation new --odometry`.\n"
    "\n";

// The flags, writing into `options` (declared once for parsing and the usage text).
Flags simulateFlags(simulation::SimulationOptions& options) {
  Flags f;
  f.path("--out", "DIR", "output folder (created)", &options.output_dir).allowEmpty();
  f.text("--scenario", "NAME", "a scenario under the assets folder (default garage), or a scenario file",
         &options.scenario)
      .allowEmpty();
  f.number("--duration", "S", "seconds to simulate, 10 scans per second (default 60)", &options.duration, {},
           "seconds");
  f.choice("--sensor", "MODEL",
           "avia (Livox Avia-like rosette, 70x77 deg, 240k pts/s; default),\n"
           "mid360 (Livox Mid-360-like, 360x59 deg, 200k pts/s),\n"
           "spinning32 (32 beams, 360 deg, 576k pts/s)",
           "avia, mid360 or spinning32", simulation::lidarModelFromName, &options.sensor, "sensor")
      .allowEmpty();
  f.number("--imu-rate", "HZ", "IMU and ground-truth trajectory rate (default 200)", &options.imu_rate, {}, "Hz");
  f.integer<decltype(options.seed)>("--seed", "N", "noise seed (default 1); the same seed gives identical files",
                                    &options.seed, {}, "a non-negative integer");
  f.toggle("--no-imu", "write no IMU stream", [&options] { options.write_imu = false; });
  f.custom("--format", FlagKind::String, "F", "scan files: pcd (binary, default) or las (1.2, point format 1)",
           [&options](const std::string& v) -> std::string {
             if (v == "pcd") options.format = simulation::ScanFileFormat::Pcd;
             else if (v == "las") options.format = simulation::ScanFileFormat::Las;
             else return "unknown format '" + v + "' (pcd or las)";
             return {};
           })
      .allowEmpty();
  f.integer<decltype(options.threads)>("--threads", "N",
                                       "worker threads (default: all cores); the output does not depend on it",
                                       &options.threads, {}, "a count");
  f.path("--assets", "DIR",
         "worlds and scenarios folder (default: $MAPSTATION_ASSETS, else the\n"
         "source tree's assets/)",
         &options.assets_dir)
      .allowEmpty();
  f.toggle("--drifted-odometry",
           "also write ground_truth/drifted_odometry.tum: scan_poses.tum with a seeded\n"
           "smooth drift (heading/tilt-rate biases, scale error), ~0.75 m ATE after 180 s",
           &options.write_drifted_odometry);
  f.number("--drift-scale", "S", "multiplies that drift (default 1; 0: no drift)", &options.drift_scale,
           FlagBounds::atLeast(0.0), "a number >= 0");
  f.toggle("--force", "replace a session already in DIR", &options.overwrite);
  return f;
}

std::string simulateUsage() {
  simulation::SimulationOptions unused;
  return kSynopsis + simulateFlags(unused).help();
}

const Command kCommand{
    "simulate",
    "write a simulated LiDAR + IMU session with ground truth",
    simulateUsage(),
    [](const std::vector<std::string>& args) -> int {
      simulation::SimulationOptions options;
      if (const std::string problem = simulateFlags(options).parse(args); !problem.empty()) {
        return usageError(kCommand, problem);
      }
      if (options.output_dir.empty()) return usageError(kCommand, "--out is required");
      if (const std::string problem = options.validate(); !problem.empty()) return usageError(kCommand, problem);
      try {
        TenPercentSteps progress;
        const auto result = simulation::simulateSession(options, &progress);
        std::cout << std::fixed << std::setprecision(2) << result.summary() << "\n"
                  << "  timing: setup " << result.seconds_setup << " s, scans " << result.seconds_scans << " s\n"
                  << "  motion: max speed " << result.limits.max_speed << " m/s, max acceleration "
                  << result.limits.max_acceleration << " m/s^2, max yaw rate "
                  << result.limits.max_yaw_rate * 180.0 / M_PI << " deg/s, clearance " << result.min_clearance << " m\n"
                  << "  wrote " << options.output_dir.string() << "/session.json\n";
        if (!result.drifted_odometry.empty()) {
          std::cout << "  drifted odometry: " << (options.output_dir / result.drifted_odometry).string() << "\n";
        }
        return 0;
      } catch (const io::IoError& e) {
        std::cerr << "mapstation simulate: " << e.what() << "\n";
        return 1;
      } catch (const std::invalid_argument& e) {
        std::cerr << "mapstation simulate: " << e.what() << "\n";
        return 1;
      }
    }};

const bool registered = registerCommand(kCommand);

}  // namespace
}  // namespace mapstation::app
