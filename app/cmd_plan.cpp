// `mapstation plan`: a full-coverage path on a grid map (BCD + E-GTSP, see core/planning).
// Only flag parsing lives here; the map and no-go readers are core/io and core/mapping.
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "command.hpp"
#include "flags.hpp"
#include "mapstation/io/atomic_file.hpp"
#include "mapstation/io/grid_map_io.hpp"
#include "mapstation/mapping/nogo_mask.hpp"
#include "mapstation/planning/coverage_planner.hpp"
#include "mapstation/planning/plan_output.hpp"

namespace mapstation::app {
namespace {

const char* const kSynopsis =
    "usage: mapstation plan MAP.yaml [--radius 0.25] [--vmax 1] [--amax 0.3] [--overlap 0]\n"
    "                       [--start x,y] [--seed N] -o PATH.csv [--json FILE] [--png FILE]\n"
    "                       [--generations 150] [--time-limit S] [--min-cell-area 2] [--robot-path FILE]\n"
    "                       [--planner full|one-direction|global-greedy|naive-lanes]\n"
    "                       [--keep-thresholds]\n"
    "\n"
    "Plans a path that covers the free space of the ROS map_server map MAP.yaml with a disc of\n"
    "--radius metres, minimising the coverage time of a robot with --vmax (m/s) and --amax (m/s²)\n"
    "that stops at sharp turns. Unknown cells and the no-go zones of <MAP stem>.nogo.png (when it\n"
    "exists) are obstacles.\n";
const char* const kExitCodes =
    "Exit codes: 0 done, 1 unreadable map or nothing to plan (no free space, start in an obstacle), 2 bad usage.";

struct PlanArguments {
  std::string map, out, json, png, robot_path;
  bool keep_thresholds = false;
  planning::CoveragePlanOptions options;
};

// The flags, writing into `a` (declared once for parsing and the usage text).
Flags planFlags(PlanArguments& a) {
  Flags f;
  f.positional("map", &a.map);
  f.number("--radius", "R", "coverage (and robot) radius in metres, default 0.25", &a.options.radius);
  f.number("--vmax", "V", "top speed in m/s, default 1", &a.options.limits.v_max);
  f.number("--amax", "A", "acceleration in m/s², default 0.3", &a.options.limits.a_max);
  f.number("--overlap", "F", "fraction of the coverage diameter neighbouring lanes share, default 0",
           &a.options.overlap);
  f.custom("--start", FlagKind::String, "x,y", "start position in the map frame (m); default: where the plan likes",
           [&a](const std::string& v) -> std::string {
             const auto comma = v.find(',');
             const auto x = comma == std::string::npos ? std::nullopt : parseNumber(v.substr(0, comma));
             const auto y = comma == std::string::npos ? std::nullopt : parseNumber(v.substr(comma + 1));
             if (!x || !y) return "--start needs x,y in metres, got '" + v + "'";
             a.options.start = Eigen::Vector2d(*x, *y);
             return {};
           });
  f.integer<std::uint64_t>("--seed", "N", "seed of the tour solver (same seed, same plan), default 1", &a.options.seed,
                           {}, "a non-negative integer");
  f.integer<int>("--generations", "N",
                 "generation budget of the tour search (deterministic: the same plan on any machine), default 150",
                 &a.options.tour_generations, FlagBounds::atLeast(0.0));
  f.number("--time-limit", "S",
           "wall-clock cap of the whole plan in seconds; it can only cut the search short\n"
           "(the report then says \"time limit\"), default none",
           &a.options.time_limit_s);
  f.number("--budget", "S", "older name of --time-limit", &a.options.time_limit_s);
  f.custom("--planner", FlagKind::String, "NAME",
           "full (default), one-direction, global-greedy or naive-lanes\n"
           "(the simpler variants, for comparison)",
           [&a](const std::string& v) -> std::string {
             if (v == "full") a.options.variant = planning::PlannerVariant::Full;
             else if (v == "one-direction") a.options.variant = planning::PlannerVariant::OneDirection;
             else if (v == "global-greedy") a.options.variant = planning::PlannerVariant::GlobalGreedy;
             else if (v == "naive-lanes") a.options.variant = planning::PlannerVariant::NaiveLanes;
             else return "unknown planner '" + v + "' (full, one-direction, global-greedy, naive-lanes)";
             return {};
           });
  f.number("--min-cell-area", "K",
           "cells of the decomposition smaller than K lane spacings squared merge into a neighbour, default 2\n"
           "(larger: fewer cells, a much faster tour search)",
           &a.options.min_cell_lane_areas);
  f.toggle("--square-turns", "join neighbouring lanes with stop-turn-go links only (no rounded U-turns)",
           [&a] { a.options.rounded_turns = false; });
  f.path("-o", "PATH.csv", "the path as x,y,t (m, m, s)", &a.out);
  f.path("--json", "FILE", "the report: coverage_time_s, length_m, turns, covered_fraction, collisions, ...", &a.json);
  f.path("--png", "FILE", "a picture of the map with the cells and the path", &a.png);
  f.path("--robot-path", "FILE",
         "the path for a robot: FILE.yaml like a nav_msgs/Path (stamped poses with headings) or\n"
         "FILE.csv as x,y,yaw,speed,t; each vertex with the time-model speed",
         &a.robot_path);
  f.toggle("--keep-thresholds",
           "use the YAML's thresholds even when they make the unknown gray 205 free\n"
           "(by default such gray counts as unknown, so the robot stays out of unmapped space)",
           &a.keep_thresholds);
  return f;
}

std::string planUsage() {
  PlanArguments unused;
  return kSynopsis + planFlags(unused).help() + "\n" + kExitCodes;
}

const Command& planCommand();

// validate() names the option as the session's JSON does; the user typed a flag.
std::string asFlagProblem(const std::string& problem) {
  static const std::pair<const char*, const char*> kFlags[] = {
      {"time_limit", "--time-limit"}, {"min_cell_lane_areas", "--min-cell-area"}, {"generations", "--generations"},
      {"radius", "--radius"},         {"overlap", "--overlap"},                   {"start", "--start"},
      {"vmax", "--vmax"},             {"amax", "--amax"}};
  for (const auto& [option, flag] : kFlags) {
    const std::string name(option);
    if (problem.compare(0, name.size(), name) == 0 && (problem.size() == name.size() || problem[name.size()] == ' ')) {
      return flag + problem.substr(name.size());
    }
  }
  return problem;
}

std::string parseArguments(const std::vector<std::string>& args, PlanArguments& a) {
  if (std::string problem = planFlags(a).parse(args); !problem.empty()) return problem;
  if (a.map.empty()) return "MAP.yaml is required";
  if (a.out.empty()) return "-o PATH.csv is required";
  if (!a.robot_path.empty()) {
    const std::string ext = std::filesystem::path(a.robot_path).extension().string();
    if (ext != ".yaml" && ext != ".yml" && ext != ".csv") return "--robot-path must end in .yaml, .yml or .csv";
  }
  if (const std::string problem = a.options.validate(); !problem.empty()) return asFlagProblem(problem);
  return {};
}

int runPlan(const std::vector<std::string>& args) {
  PlanArguments a;
  if (const std::string problem = parseArguments(args, a); !problem.empty()) return usageError(planCommand(), problem);

  io::GridLoadOptions load;
  const io::GridMapYaml yaml = io::readGridMapYaml(a.map);
  load.gray205_as_unknown = !a.keep_thresholds && io::unknownGrayCountsAsFree(yaml);
  io::ReadReport report;
  const geometry::OccupancyGrid grid = io::readGridMap(a.map, &report, load);
  for (const auto& w : report.warnings) std::cerr << "mapstation plan: warning: " << w << "\n";
  if (load.gray205_as_unknown) {
    std::cerr << "mapstation plan: note: " << a.map
              << ": gray 205 is planned as unknown (use --keep-thresholds to plan it as free)\n";
  }
  std::vector<std::uint8_t> nogo;
  if (const auto mask = mapping::readNoGoMaskFor(a.map, grid.width, grid.height)) {
    nogo = mask->nogo;
    std::cout << "no-go zones  " << mapping::noGoMaskPathFor(a.map).string() << " (" << mask->count() << " cells)\n";
  }
  planning::CoveragePlan plan;
  try {
    plan = planning::planCoverage(grid, nogo, a.options);
  } catch (const planning::PlanningError& e) {
    std::cerr << "mapstation plan: error: " << a.map << ": " << e.what() << "\n";
    return 1;
  }
  io::writeFileAtomically(a.out, planning::planCsv(plan));
  std::cout << "map          " << a.map << " (" << grid.width << " x " << grid.height << " cells, "
            << grid.resolution << " m)\n"
            << plan.summary() << "\n" << plan.uncoveredSummary() << "\nwrote " << a.out << "\n";
  if (plan.start_snapped) std::cout << "note: the start was moved to the nearest cell where the robot fits\n";
  if (!a.json.empty()) {
    io::writeFileAtomically(a.json, planning::planReport(plan, a.options).dump(2) + "\n");
    std::cout << "wrote " << a.json << "\n";
  }
  if (!a.robot_path.empty()) {
    const bool csv = std::filesystem::path(a.robot_path).extension() == ".csv";
    io::writeFileAtomically(a.robot_path, csv ? planning::planRobotPathCsv(plan) : planning::planRobotPathYaml(plan));
    std::cout << "wrote " << a.robot_path << "\n";
  }
  if (!a.png.empty()) {
    planning::writePlanImage(a.png, grid, nogo, plan);
    std::cout << "wrote " << a.png << "\n";
  }
  return 0;
}

const Command& planCommand() {
  static const Command command{"plan", "plan a full-coverage path on a grid map (BCD + E-GTSP)", planUsage(),
                               runPlan};
  return command;
}

const bool registered = registerCommand(planCommand());

}  // namespace
}  // namespace mapstation::app
