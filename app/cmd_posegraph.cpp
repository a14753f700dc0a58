// `mapstation posegraph`: optimizes a g2o / TORO pose graph file. Only flag parsing lives here;
// the solver is core/posegraph, the reader and writer core/io.
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "command.hpp"
#include "flags.hpp"
#include "mapstation/io/atomic_file.hpp"
#include "mapstation/io/error.hpp"
#include "mapstation/io/posegraph_io.hpp"
#include "mapstation/pipeline/posegraph_options.hpp"
#include "mapstation/posegraph/cost.hpp"
#include "mapstation/posegraph/g2o_graph.hpp"
#include "mapstation/posegraph/initialization.hpp"
#include "mapstation/posegraph/optimizer.hpp"
#include "mapstation/posegraph/summary_json.hpp"

namespace mapstation::app {
namespace {

const char* const kSynopsis =
    "usage: mapstation posegraph IN.g2o -o OUT.g2o [--param tait-bryan|quaternion|rodrigues]\n"
    "                            [--init file|odometry|chordal] [--robust none|huber|cauchy]\n"
    "                            [--robust-scale S] [--solver auto|cholmod|eigen-ldlt] [--max-iterations N]\n"
    "                            [--threads N] [--json FILE]\n"
    "\n"
    "Optimizes the pose graph IN (g2o VERTEX_SE2/EDGE_SE2, VERTEX_SE3:QUAT/EDGE_SE3:QUAT, FIX, or TORO)\n"
    "with Levenberg-Marquardt, minimizing g2o's chi2, and writes OUT (g2o): the optimized VERTEX lines\n"
    "and the original edges and FIX lines.\n";
const char* const kFooter =
    "Without a FIX line the first vertex is fixed. Prints the summary and the suspect edges (chi2 above\n"
    "the 99.9 % quantile at the solution).\n"
    "Exit codes: 0 done, 1 unreadable input or failed optimization, 2 bad usage.";

const Command& posegraphCommand();

struct Arguments {
  std::string input, output, json;
  posegraph::Initialization init = posegraph::Initialization::Chordal;
  // The pose-graph step's options (its table gives the flags); `init` is the file's own below.
  pipeline::PosegraphStepOptions step = pipeline::posegraphStepOptionTable().defaults();
};

// The flags, writing into `out` (declared once for parsing and the usage text).
Flags posegraphFlags(Arguments& out) {
  Flags f;
  f.positional("input file", &out.input);
  f.path("-o", "OUT.g2o", "the optimized graph (g2o)", &out.output).alias("--output");
  f.choice("--init", "NAME",
           "start: the file's VERTEX lines, the odometry chain / spanning tree, or the\n"
           "chordal relaxation (default; reaches the global optimum where odometry starts fail)",
           "file, odometry, chordal", posegraph::initializationFromName, &out.init);
  // The solver's options from the pose-graph step's table (the step's "init" names session pose
  // sets, so the file's --init above is its own).
  const auto& table = pipeline::posegraphStepOptionTable();
  for (const auto& field : table.fields()) {
    if (field.spec.name != "init") f.option(table, field.spec.name, &out.step);
  }
  f.path("--json", "FILE", "also write the summary (costs, per-iteration log, timings, suspects) as JSON", &out.json);
  return f;
}

std::string posegraphUsage() {
  Arguments unused;
  return kSynopsis + posegraphFlags(unused).help() + "\n" + kFooter;
}

std::string parseArguments(const std::vector<std::string>& args, Arguments& out) {
  if (std::string problem = posegraphFlags(out).parse(args); !problem.empty()) return problem;
  if (out.input.empty()) return "missing IN (a g2o or TORO pose graph file)";
  if (out.output.empty()) return "-o OUT.g2o is required";
  if (const std::string problem = out.step.solver.validate(); !problem.empty()) return problem;
  return {};
}

int runPosegraph(const std::vector<std::string>& args) {
  Arguments a;
  if (const std::string problem = parseArguments(args, a); !problem.empty()) {
    return usageError(posegraphCommand(), problem);
  }
  const io::PoseGraphFile file = io::readPoseGraph(a.input);  // IoError names the file and line
  if (file.edgeCount() == 0) {
    std::cerr << "mapstation posegraph: error: " << a.input << " has no edges to optimize\n";
    return 1;
  }
  const posegraph::GraphFromFile in = posegraph::graphFromFile(file);
  posegraph::Values start;
  try {
    start = posegraph::initialValues(in.graph, in.values, a.init);
  } catch (const std::invalid_argument& e) {
    std::cerr << "mapstation posegraph: error: " << a.input << ": " << e.what() << "\n";
    return 1;
  }
  const posegraph::OptimizationResult result = posegraph::optimize(in.graph, start, a.step.solver);
  const posegraph::Summary& s = result.summary;
  std::cout << "input        " << a.input << " (" << in.graph.dimension << "D, " << in.graph.vertices.size()
            << " vertices, " << in.graph.edgeCount() << " edges"
            << (in.vertices_without_guess ? ", " + std::to_string(in.vertices_without_guess) + " without VERTEX line" : "")
            << ")\n"
            << "init         " << posegraph::initializationName(a.init) << "\n"
            << s.fullReport();
  const double f = posegraph::seSyncObjective(in.graph, result.values);
  std::cout << "SE-Sync f    " << f << "\n";
  const std::size_t shown = std::min<std::size_t>(10, s.suspects.size());
  for (std::size_t k = 0; k < shown; ++k) {
    std::cout << "suspect      edge " << s.suspects[k].from << " -> " << s.suspects[k].to << " chi2 " << s.suspects[k].chi2 << "\n";
  }
  if (s.suspects.size() > shown) std::cout << "suspect      ... " << s.suspects.size() - shown << " more\n";
  if (!s.usable()) {
    std::cerr << "mapstation posegraph: error: " << a.input << ": the optimization failed: " << s.message << "\n";
    return 1;
  }
  io::writePoseGraph(a.output, posegraph::withVertices(file, result.values));
  std::cout << "wrote " << a.output << "\n";
  if (!a.json.empty()) {
    nlohmann::json j = posegraph::summaryJson(s);
    j["input"] = a.input;
    j["output"] = a.output;
    j["init"] = posegraph::initializationName(a.init);
    j["sesync_f"] = f;
    io::writeFileAtomically(a.json, j.dump(2) + "\n");
    std::cout << "wrote " << a.json << "\n";
  }
  return 0;
}

const Command& posegraphCommand() {
  static const Command command{"posegraph", "optimize a g2o / TORO pose graph (LM, chordal initialization)",
                               posegraphUsage(),
                               runPosegraph};
  return command;
}

const bool registered = registerCommand(posegraphCommand());

}  // namespace
}  // namespace mapstation::app
