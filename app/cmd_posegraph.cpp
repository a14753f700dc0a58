// `mapstation posegraph`: optimizes a g2o / TORO pose graph file. Only flag parsing lives here;
// the solver is core/posegraph, the reader and writer core/io.
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "command.hpp"
#include "mapstation/io/atomic_file.hpp"
#include "mapstation/io/error.hpp"
#include "mapstation/io/posegraph_io.hpp"
#include "mapstation/posegraph/cost.hpp"
#include "mapstation/posegraph/g2o_graph.hpp"
#include "mapstation/posegraph/initialization.hpp"
#include "mapstation/posegraph/optimizer.hpp"
#include "mapstation/posegraph/summary_json.hpp"

namespace mapstation::app {
namespace {

const char* const kUsage =
    "usage: mapstation posegraph IN.g2o -o OUT.g2o [--param tait-bryan|quaternion|rodrigues]\n"
    "                            [--init file|odometry|chordal] [--robust none|huber|cauchy]\n"
    "                            [--robust-scale S] [--solver auto|cholmod|eigen-ldlt] [--max-iterations N]\n"
    "                            [--threads N] [--json FILE]\n"
    "\n"
    "Optimizes the pose graph IN (g2o VERTEX_SE2/EDGE_SE2, VERTEX_SE3:QUAT/EDGE_SE3:QUAT, FIX, or TORO)\n"
    "with Levenberg-Marquardt, minimizing g2o's chi2, and writes OUT (g2o): the optimized VERTEX lines\n"
    "and the original edges and FIX lines.\n"
    "  --param          rotation parameterization, default quaternion\n"
    "  --init           start: the file's VERTEX lines, the odometry chain / spanning tree, or the\n"
    "                   chordal relaxation (default; reaches the global optimum where odometry starts fail)\n"
    "  --robust         kernel on every edge, default none; --robust-scale in sigmas, default 3\n"
    "  --solver         sparse Cholesky: auto (default: CHOLMOD supernodal when the factor is dense,\n"
    "                   else Eigen's simplicial LDL'), cholmod, eigen-ldlt\n"
    "  --max-iterations default 100\n"
    "  --threads        0 = all cores (default)\n"
    "  --json FILE      also write the summary (costs, per-iteration log, timings, suspects) as JSON\n"
    "Without a FIX line the first vertex is fixed. Prints the summary and the suspect edges (chi2 above\n"
    "the 99.9 % quantile at the solution).\n"
    "Exit codes: 0 done, 1 unreadable input or failed optimization, 2 bad usage.";

const Command& posegraphCommand();

struct Arguments {
  std::string input, output, json;
  posegraph::Initialization init = posegraph::Initialization::Chordal;
  posegraph::OptimizerOptions options;
};

std::string parseArguments(const std::vector<std::string>& args, Arguments& out) {
  out.options.robust.scale = 3.0;
  for (std::size_t i = 0; i < args.size(); ++i) {
    std::string flag = args[i];
    std::optional<std::string> value;
    if (const auto eq = flag.find('='); flag.rfind("--", 0) == 0 && eq != std::string::npos) {
      value = flag.substr(eq + 1);
      flag = flag.substr(0, eq);
    }
    if (flag.empty() || flag[0] != '-') {
      if (!out.input.empty()) return "more than one input file ('" + out.input + "', '" + flag + "')";
      out.input = flag;
      continue;
    }
    const bool known = flag == "-o" || flag == "--output" || flag == "--param" || flag == "--init" ||
                       flag == "--robust" || flag == "--robust-scale" || flag == "--solver" ||
                       flag == "--max-iterations" || flag == "--threads" || flag == "--json";
    if (!known) return "unknown argument '" + args[i] + "'";
    if (!value) {
      if (i + 1 >= args.size()) return flag + " needs a value";
      value = args[++i];
    }
    const std::string& v = *value;
    if (v.empty()) return flag + " needs a value";
    if (flag == "-o" || flag == "--output") {
      out.output = v;
    } else if (flag == "--json") {
      out.json = v;
    } else if (flag == "--param") {
      const auto p = posegraph::parameterizationFromName(v);
      if (!p) return "unknown --param '" + v + "' (tait-bryan, quaternion, rodrigues)";
      out.options.parameterization = *p;
    } else if (flag == "--init") {
      const auto init = posegraph::initializationFromName(v);
      if (!init) return "unknown --init '" + v + "' (file, odometry, chordal)";
      out.init = *init;
    } else if (flag == "--robust") {
      const auto kernel = posegraph::robustKernelFromName(v);
      if (!kernel) return "unknown --robust '" + v + "' (none, huber, cauchy)";
      out.options.robust.type = *kernel;
    } else if (flag == "--robust-scale") {
      const auto number = parseNumber(v);
      if (!number || *number <= 0.0) return "--robust-scale needs a positive number, got '" + v + "'";
      out.options.robust.scale = *number;
    } else if (flag == "--solver") {
      const auto solver = posegraph::linearSolverFromName(v);
      if (!solver) return "unknown --solver '" + v + "' (auto, cholmod, eigen-ldlt)";
      out.options.linear_solver = *solver;
    } else if (flag == "--max-iterations") {
      const auto n = parseInteger<int>(v);
      if (!n || *n < 0) return "--max-iterations needs an integer >= 0, got '" + v + "'";
      out.options.max_iterations = *n;
    } else if (flag == "--threads") {
      const auto n = parseInteger<int>(v);
      if (!n || *n < 0) return "--threads needs an integer >= 0, got '" + v + "'";
      out.options.threads = *n;
    }
  }
  if (out.input.empty()) return "missing IN (a g2o or TORO pose graph file)";
  if (out.output.empty()) return "-o OUT.g2o is required";
  if (const std::string problem = out.options.validate(); !problem.empty()) return problem;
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
  const posegraph::OptimizationResult result = posegraph::optimize(in.graph, start, a.options);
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
  static const Command command{"posegraph", "optimize a g2o / TORO pose graph (LM, chordal initialization)", kUsage,
                               runPosegraph};
  return command;
}

const bool registered = registerCommand(posegraphCommand());

}  // namespace
}  // namespace mapstation::app
