// `mapstation simulate`: writes a simulated mapping session with ground truth (flags ->
// SimulationOptions; the work is core/simulation's simulateSession).
#include <charconv>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <stdexcept>

#include "command.hpp"
#include "mapstation/io/error.hpp"
#include "mapstation/simulation/session_simulator.hpp"

namespace mapstation::app {
namespace {

const char* const kUsage =
    "usage: mapstation simulate --out DIR [--scenario garage|warehouse|FILE.json] [--duration 60]\n"
    "                           [--sensor avia|mid360|spinning32] [--imu-rate 200] [--seed N]\n"
    "                           [--no-imu] [--format pcd|las] [--threads N] [--assets DIR] [--force]\n"
    "\n"
    "Simulates a LiDAR + IMU mapping session in a built-in world and writes it as a session folder:\n"
    "session.json, scans/scan_NNNNNN.pcd (sensor frame, per-point time from the scan start; LAS:\n"
    "absolute gps_time), imu.csv, and the ground truth under ground_truth/ (trajectory.tum at the\n"
    "IMU rate, scan_poses.tum at each scan end; LiDAR frame). session.json holds no pose.\n"
    "\n"
    "  --out DIR        output folder (created)\n"
    "  --scenario NAME  a scenario under the assets folder (default garage), or a scenario file\n"
    "  --duration S     seconds to simulate, 10 scans per second (default 60)\n"
    "  --sensor MODEL   avia (Livox Avia-like rosette, 70x77 deg, 240k pts/s; default),\n"
    "                   mid360 (Livox Mid-360-like, 360x59 deg, 200k pts/s),\n"
    "                   spinning32 (32 beams, 360 deg, 576k pts/s)\n"
    "  --imu-rate HZ    IMU and ground-truth trajectory rate (default 200)\n"
    "  --seed N         noise seed (default 1); the same seed gives identical files\n"
    "  --no-imu         write no IMU stream\n"
    "  --format F       scan files: pcd (binary, default) or las (1.2, point format 1)\n"
    "  --threads N      worker threads (default: all cores); the output does not depend on it\n"
    "  --assets DIR     worlds and scenarios folder (default: $MAPSTATION_ASSETS, else the\n"
    "                   source tree's assets/)\n"
    "  --force          replace a session already in DIR";

// Stores a parsed flag value; false when it did not parse.
template <class T>
bool assign(const std::optional<T>& parsed, T& out) {
  if (!parsed) return false;
  out = *parsed;
  return true;
}

const Command kCommand{
    "simulate",
    "write a simulated LiDAR + IMU session with ground truth",
    kUsage,
    [](const std::vector<std::string>& args) -> int {
      simulation::SimulationOptions options;
      for (std::size_t i = 0; i < args.size(); ++i) {
        const std::string& a = args[i];
        if (a == "--no-imu") {
          options.write_imu = false;
          continue;
        }
        if (a == "--force") {
          options.overwrite = true;
          continue;
        }
        const bool takes_value = a == "--out" || a == "--scenario" || a == "--duration" || a == "--sensor" ||
                                 a == "--imu-rate" || a == "--seed" || a == "--format" || a == "--threads" ||
                                 a == "--assets";
        if (!takes_value) return usageError(kCommand, "unknown argument '" + a + "'");
        if (i + 1 >= args.size()) return usageError(kCommand, a + " needs a value");
        const std::string& v = args[++i];
        if (a == "--out") {
          options.output_dir = v;
        } else if (a == "--scenario") {
          options.scenario = v;
        } else if (a == "--assets") {
          options.assets_dir = v;
        } else if (a == "--duration") {
          if (!assign(parseNumber(v), options.duration)) return usageError(kCommand, "--duration needs seconds, got '" + v + "'");
        } else if (a == "--imu-rate") {
          if (!assign(parseNumber(v), options.imu_rate)) return usageError(kCommand, "--imu-rate needs Hz, got '" + v + "'");
        } else if (a == "--seed") {
          if (!assign(parseInteger<decltype(options.seed)>(v), options.seed)) return usageError(kCommand, "--seed needs a non-negative integer, got '" + v + "'");
        } else if (a == "--threads") {
          if (!assign(parseInteger<decltype(options.threads)>(v), options.threads)) return usageError(kCommand, "--threads needs a count, got '" + v + "'");
        } else if (a == "--sensor") {
          const auto model = simulation::lidarModelFromName(v);
          if (!model) return usageError(kCommand, "unknown sensor '" + v + "' (avia, mid360 or spinning32)");
          options.sensor = *model;
        } else if (a == "--format") {
          if (v == "pcd") options.format = simulation::ScanFileFormat::Pcd;
          else if (v == "las") options.format = simulation::ScanFileFormat::Las;
          else return usageError(kCommand, "unknown format '" + v + "' (pcd or las)");
        }
      }
      if (options.output_dir.empty()) return usageError(kCommand, "--out is required");
      if (const std::string problem = options.validate(); !problem.empty()) return usageError(kCommand, problem);
      try {
        int last_percent = -1;
        const auto result = simulation::simulateSession(options, [&](double fraction, const std::string&) {
          const int percent = static_cast<int>(fraction * 100.0);
          if (percent / 10 != last_percent / 10) {
            std::cerr << "  " << percent << "% of the scans\n";
            last_percent = percent;
          }
        });
        std::cout << std::fixed << std::setprecision(2) << result.summary() << "\n"
                  << "  timing: setup " << result.seconds_setup << " s, scans " << result.seconds_scans << " s\n"
                  << "  motion: max speed " << result.limits.max_speed << " m/s, max acceleration "
                  << result.limits.max_acceleration << " m/s^2, max yaw rate "
                  << result.limits.max_yaw_rate * 180.0 / M_PI << " deg/s, clearance " << result.min_clearance << " m\n"
                  << "  wrote " << options.output_dir.string() << "/session.json\n";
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
