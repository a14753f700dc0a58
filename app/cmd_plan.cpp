// `mapstation plan`: a full-coverage path on a grid map (BCD + E-GTSP, see core/planning).
// Only flag parsing lives here; the map, its no-go mask and the planning are pipeline::planOnMapFile.
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "command.hpp"
#include "flags.hpp"
#include "mapstation/io/atomic_file.hpp"
#include "mapstation/io/error.hpp"
#include "mapstation/pipeline/plan_map_file.hpp"
#include "mapstation/pipeline/plan_options.hpp"
#include "mapstation/planning/coverage_planner.hpp"
#include "mapstation/planning/plan_output.hpp"

namespace mapstation::app {
namespace {

const char* const kSynopsis =
    "usage: mapstation plan MAP.yaml [--radius R] [--v-max V] [--a-max A] [--overlap F]\n"
    "                       [--start x,y] [--seed N] -o PATH.csv [--json FILE] [--png FILE]\n"
    "                       [--generations N] [--time-limit S] [--min-cell-area K] [--robot-path FILE]\n"
    "                       [--planner full|one-direction|global-greedy|naive-lanes]\n"
    "                       [--keep-thresholds]\n"
    "\n"
    "Plans a path that covers the free space of the ROS map_server map MAP.yaml with a disc of\n"
    "--radius metres, minimising the coverage time of a robot with --v-max (m/s) and --a-max (m/s²)\n"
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
  // Every option of the plan's table (the plan step's JSON settings use the same names).
  const auto& table = pipeline::planOptionTable();
  for (const auto& field : table.fields()) {
    if (field.spec.ignored) continue;
    Flags::Flag& flag = f.option(table, field.spec.name, &a.options);
    // The command's older name of the wall-clock cap (the step's "budget" key means nothing now).
    if (field.spec.name == "time_limit") flag.alias("--budget");
  }
  f.toggle("--square-turns", "the same as --rounded-turns false", [&a] { a.options.rounded_turns = false; });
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
  for (const auto& spec : pipeline::planOptionTable().specs()) {
    std::vector<std::string> names = spec.aliases;
    names.push_back(spec.name);
    for (const std::string& name : names) {
      if (problem.compare(0, name.size(), name) == 0 && (problem.size() == name.size() || problem[name.size()] == ' ')) {
        return options::OptionSpec::flagName(name) + problem.substr(name.size());
      }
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

  pipeline::PlannedMap planned;
  try {
    planned = pipeline::planOnMapFile(a.map, a.options, a.keep_thresholds);
  } catch (const io::IoError&) {
    throw;  // names the file; main prints it
  } catch (const std::runtime_error& e) {
    std::cerr << "mapstation plan: error: " << e.what() << "\n";
    return 1;
  }
  for (const auto& w : planned.warnings) std::cerr << "mapstation plan: warning: " << w << "\n";
  if (planned.gray205_as_unknown) {
    std::cerr << "mapstation plan: note: " << a.map
              << ": gray 205 is planned as unknown (use --keep-thresholds to plan it as free)\n";
  }
  if (!planned.nogo_file.empty()) {
    std::cout << "no-go zones  " << planned.nogo_file.string() << " (" << planned.nogo_cells << " cells)\n";
  }
  const geometry::OccupancyGrid& grid = planned.grid;
  const planning::CoveragePlan& plan = planned.plan;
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
    planning::writePlanImage(a.png, grid, planned.nogo, plan);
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
