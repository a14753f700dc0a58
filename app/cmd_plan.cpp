// `mapstation plan`: a full-coverage path on a grid map (BCD + E-GTSP, see core/planning).
// Only flag parsing lives here; the map and no-go readers are core/io and core/mapping.
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "command.hpp"
#include "mapstation/io/atomic_file.hpp"
#include "mapstation/io/grid_map_io.hpp"
#include "mapstation/mapping/nogo_mask.hpp"
#include "mapstation/planning/coverage_planner.hpp"
#include "mapstation/planning/plan_output.hpp"

namespace mapstation::app {
namespace {

const char* const kUsage =
    "usage: mapstation plan MAP.yaml [--radius 0.25] [--vmax 1] [--amax 0.3] [--overlap 0]\n"
    "                       [--start x,y] [--seed N] -o PATH.csv [--json FILE] [--png FILE]\n"
    "                       [--budget 10] [--planner full|one-direction|global-greedy|naive-lanes]\n"
    "                       [--keep-thresholds]\n"
    "\n"
    "Plans a path that covers the free space of the ROS map_server map MAP.yaml with a disc of\n"
    "--radius metres, minimising the coverage time of a robot with --vmax (m/s) and --amax (m/s²)\n"
    "that stops at sharp turns. Unknown cells and the no-go zones of <MAP stem>.nogo.png (when it\n"
    "exists) are obstacles.\n"
    "  --overlap        fraction of the coverage diameter neighbouring lanes share, default 0\n"
    "  --start x,y      start position in the map frame (m); default: where the plan likes\n"
    "  --seed N         seed of the tour solver (same seed, same plan), default 1\n"
    "  --budget S       time budget of the tour solver in seconds, default 10\n"
    "  -o PATH.csv      the path as x,y,t (m, m, s)\n"
    "  --json FILE      the report: coverage_time_s, length_m, turns, covered_fraction, collisions, ...\n"
    "  --png FILE       a picture of the map with the cells and the path\n"
    "  --keep-thresholds  use the YAML's thresholds even when they make the unknown gray 205 free\n"
    "                   (by default such gray counts as unknown, so the robot stays out of unmapped space)\n"
    "Exit codes: 0 done, 1 unreadable map or nothing to plan (no free space, start in an obstacle), 2 bad usage.";

const Command& planCommand();

struct PlanArguments {
  std::string map, out, json, png;
  bool keep_thresholds = false;
  planning::CoveragePlanOptions options;
};

std::string parseArguments(const std::vector<std::string>& args, PlanArguments& a) {
  for (std::size_t i = 0; i < args.size(); ++i) {
    std::string flag = args[i];
    std::optional<std::string> value;
    if (const auto eq = flag.find('='); flag.rfind("--", 0) == 0 && eq != std::string::npos) {
      value = flag.substr(eq + 1);
      flag = flag.substr(0, eq);
    }
    if (flag.empty() || flag[0] != '-') {
      if (!a.map.empty()) return "more than one map given ('" + a.map + "' and '" + flag + "')";
      a.map = flag;
      continue;
    }
    if (flag == "--keep-thresholds") {
      a.keep_thresholds = true;
      continue;
    }
    const bool known = flag == "--radius" || flag == "--vmax" || flag == "--amax" || flag == "--overlap" ||
                       flag == "--start" || flag == "--seed" || flag == "-o" || flag == "--json" ||
                       flag == "--png" || flag == "--budget" || flag == "--planner";
    if (!known) return "unknown argument '" + args[i] + "'";
    if (!value) {
      if (i + 1 >= args.size()) return flag + " needs a value";
      value = args[++i];
    }
    const std::string& v = *value;
    if (v.empty()) return flag + " needs a value";
    const auto number = [&](double& target) -> std::string {
      const auto n = parseNumber(v);
      if (!n) return flag + " needs a number, got '" + v + "'";
      target = *n;
      return {};
    };
    std::string problem;
    if (flag == "--radius") problem = number(a.options.radius);
    else if (flag == "--vmax") problem = number(a.options.limits.v_max);
    else if (flag == "--amax") problem = number(a.options.limits.a_max);
    else if (flag == "--overlap") problem = number(a.options.overlap);
    else if (flag == "--budget") problem = number(a.options.time_budget_s);
    else if (flag == "-o") a.out = v;
    else if (flag == "--json") a.json = v;
    else if (flag == "--png") a.png = v;
    else if (flag == "--seed") {
      const auto s = parseInteger<std::uint64_t>(v);
      if (!s) return "--seed needs a non-negative integer, got '" + v + "'";
      a.options.seed = *s;
    } else if (flag == "--start") {
      const auto comma = v.find(',');
      const auto x = comma == std::string::npos ? std::nullopt : parseNumber(v.substr(0, comma));
      const auto y = comma == std::string::npos ? std::nullopt : parseNumber(v.substr(comma + 1));
      if (!x || !y) return "--start needs x,y in metres, got '" + v + "'";
      a.options.start = Eigen::Vector2d(*x, *y);
    } else if (flag == "--planner") {
      if (v == "full") a.options.variant = planning::PlannerVariant::Full;
      else if (v == "one-direction") a.options.variant = planning::PlannerVariant::OneDirection;
      else if (v == "global-greedy") a.options.variant = planning::PlannerVariant::GlobalGreedy;
      else if (v == "naive-lanes") a.options.variant = planning::PlannerVariant::NaiveLanes;
      else return "unknown planner '" + v + "' (full, one-direction, global-greedy, naive-lanes)";
    }
    if (!problem.empty()) return problem;
  }
  if (a.map.empty()) return "MAP.yaml is required";
  if (a.out.empty()) return "-o PATH.csv is required";
  if (const std::string problem = a.options.validate(); !problem.empty()) return "--" + problem;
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
            << plan.summary() << "\nwrote " << a.out << "\n";
  if (plan.start_snapped) std::cout << "note: the start was moved to the nearest cell where the robot fits\n";
  if (!a.json.empty()) {
    io::writeFileAtomically(a.json, planning::planReport(plan, a.options).dump(2) + "\n");
    std::cout << "wrote " << a.json << "\n";
  }
  if (!a.png.empty()) {
    planning::writePlanImage(a.png, grid, nogo, plan);
    std::cout << "wrote " << a.png << "\n";
  }
  return 0;
}

const Command& planCommand() {
  static const Command command{"plan", "plan a full-coverage path on a grid map (BCD + E-GTSP)", kUsage, runPlan};
  return command;
}

const bool registered = registerCommand(planCommand());

}  // namespace
}  // namespace mapstation::app
