// posegraph_bench: ours vs Ceres 2.1 on the shared pose-graph benchmarks, from the same start.
// Every run is a child process (fork), so its peak memory (ru_maxrss) is its own; times are the
// median of --repeats runs; chi2 and f are evaluated by our own evaluators for both solvers.
//   posegraph_bench [--data DIR] [--files a.g2o,b.g2o] [--inits chordal,file] [--repeats 3]
//                   [--methods ours,ours-amd,ours-nesdis,ours-cholmod,ours-eigen,ceres]
//                   [--threads 0] [--function-tolerance 1e-8] [--max-iterations 100]
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "ceres_peer.hpp"
#include "mapstation/io/posegraph_io.hpp"
#include "mapstation/posegraph/cost.hpp"
#include "mapstation/posegraph/g2o_graph.hpp"
#include "mapstation/posegraph/initialization.hpp"
#include "mapstation/posegraph/optimizer.hpp"

namespace fs = std::filesystem;
using namespace mapstation;
using namespace mapstation::posegraph;

namespace {

struct Reference { double fstar = 0.0, best_chi2 = 0.0; };

std::map<std::string, Reference> readReferences(const fs::path& csv) {
  std::map<std::string, Reference> refs;
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) cells.push_back(cell);
    if (cells.size() < 4 || cells[2].empty() || cells[3].empty()) continue;
    refs[cells[0]] = {std::stod(cells[2]), std::stod(cells[3])};
  }
  return refs;
}

// What a child reports back through the pipe.
struct RunReport {
  int ok = 0;
  double chi2 = 0.0, f = 0.0, seconds = 0.0, cpu_seconds = 0.0, init_seconds = 0.0;
  int iterations = 0, threads = 0;
  long max_rss_kb = 0;
  std::size_t poses = 0, edges = 0;
  char init_used[16] = {0};
  char termination[160] = {0};
};

// ours: the defaults (linear solver auto); ours-amd / ours-nesdis / ours-cholmod: CHOLMOD with the block AMD, block nested dissection or
// CHOLMOD's own ordering; ours-eigen: Eigen's SimplicialLDLT; ceres: the peer.
enum class Method { Ours, OursAmd, OursNesdis, OursCholmodOrdering, OursEigen, Ceres };
const char* methodName(Method m) {
  switch (m) {
    case Method::Ours: return "ours";
    case Method::OursAmd: return "ours-amd";
    case Method::OursNesdis: return "ours-nesdis";
    case Method::OursCholmodOrdering: return "ours-cholmod";
    case Method::OursEigen: return "ours-eigen";
    case Method::Ceres: return "ceres";
  }
  return "";
}
std::optional<Method> methodFromName(const std::string& name) {
  for (Method m : {Method::Ours, Method::OursAmd, Method::OursNesdis, Method::OursCholmodOrdering, Method::OursEigen, Method::Ceres}) {
    if (name == methodName(m)) return m;
  }
  return std::nullopt;
}

struct Config {
  fs::path data;
  std::vector<std::string> files, inits = {"chordal", "file"};
  std::vector<Method> methods = {Method::Ours, Method::OursAmd, Method::OursEigen, Method::Ceres};
  int repeats = 3, threads = 0, max_iterations = 100;
  double function_tolerance = 1e-8;
};

RunReport runOnce(const Config& c, const std::string& file, const std::string& init_name, Method method) {
  RunReport r;
  const io::PoseGraphFile pg = io::readPoseGraph(c.data / file);
  const GraphFromFile in = graphFromFile(pg);
  r.poses = in.graph.vertices.size();
  r.edges = in.graph.edgeCount();
  Initialization init = *initializationFromName(init_name);
  if (init == Initialization::File && in.vertices_without_guess > 0) init = Initialization::Odometry;
  std::snprintf(r.init_used, sizeof r.init_used, "%s", initializationName(init));
  const auto t0 = std::chrono::steady_clock::now();
  const Values start = initialValues(in.graph, in.values, init);
  r.init_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  Values solution;
  std::string termination;
  // CPU time of the solve (user + system, all threads): steadier than wall time on a shared machine.
  const auto cpuNow = [] {
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    return u.ru_utime.tv_sec + u.ru_stime.tv_sec + 1e-6 * (u.ru_utime.tv_usec + u.ru_stime.tv_usec);
  };
  const double cpu_start = cpuNow();
  if (method == Method::Ceres) {
    const bench::CeresRun run = bench::solveWithCeres(in.graph, start, c.max_iterations, c.function_tolerance, c.threads > 0 ? c.threads : static_cast<int>(std::thread::hardware_concurrency()));
    solution = run.values;
    r.seconds = run.seconds;
    r.iterations = run.iterations;
    r.threads = run.threads_used;
    termination = run.termination;
  } else {
    OptimizerOptions options;
    options.max_iterations = c.max_iterations;
    options.function_tolerance = c.function_tolerance;
    options.threads = c.threads;
    options.linear_solver = method == Method::Ours        ? LinearSolverType::Auto
                            : method == Method::OursEigen ? LinearSolverType::EigenLDLT
                                                          : LinearSolverType::Cholmod;
    options.ordering = method == Method::OursNesdis            ? FillOrdering::BlockNestedDissection
                       : method == Method::OursCholmodOrdering ? FillOrdering::CholmodDefault
                                                               : FillOrdering::BlockAmd;
    const OptimizationResult result = optimize(in.graph, start, options);
    solution = result.values;
    r.seconds = result.summary.total_seconds;
    r.iterations = result.summary.iterations;
    r.threads = result.summary.threads_used;
    termination = std::string(terminationName(result.summary.termination)) + ", " +
                  linearSolverName(result.summary.linear_solver_used);
    if (result.summary.non_pd_information) termination += ", " + std::to_string(result.summary.non_pd_information) + " non-PD info projected";
  }
  r.cpu_seconds = cpuNow() - cpu_start;
  std::snprintf(r.termination, sizeof r.termination, "%s", termination.c_str());
  r.chi2 = g2oChi2(in.graph, solution);
  r.f = seSyncObjective(in.graph, solution);
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  r.max_rss_kb = usage.ru_maxrss;
  r.ok = 1;
  return r;
}

// Runs in a child so that ru_maxrss is this run's alone.
RunReport runInChild(const Config& c, const std::string& file, const std::string& init, Method method) {
  int fds[2];
  if (pipe(fds) != 0) throw std::runtime_error("pipe failed");
  const pid_t pid = fork();
  if (pid == 0) {
    close(fds[0]);
    RunReport r;
    try {
      r = runOnce(c, file, init, method);
    } catch (const std::exception& e) {
      std::snprintf(r.termination, sizeof r.termination, "error: %s", e.what());
    }
    const ssize_t written = write(fds[1], &r, sizeof r);
    _exit(written == static_cast<ssize_t>(sizeof r) ? 0 : 1);
  }
  close(fds[1]);
  RunReport r;
  const ssize_t got = read(fds[0], &r, sizeof r);
  close(fds[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  if (got != static_cast<ssize_t>(sizeof r)) std::snprintf(r.termination, sizeof r.termination, "child crashed (status %d)", status);
  return r;
}

std::vector<std::string> splitList(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  Config c;
  c.data = MAPSTATION_POSEGRAPH_DATA_DIR;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const auto next = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::cerr << a << " needs a value\n";
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--data") c.data = next();
    else if (a == "--files") c.files = splitList(next());
    else if (a == "--inits") c.inits = splitList(next());
    else if (a == "--repeats") c.repeats = std::stoi(next());
    else if (a == "--threads") c.threads = std::stoi(next());
    else if (a == "--methods") {
      c.methods.clear();
      for (const std::string& name : splitList(next())) {
        const auto m = methodFromName(name);
        if (!m) {
          std::cerr << "unknown method '" << name << "' (ours, ours-amd, ours-nesdis, ours-cholmod, ours-eigen, ceres)\n";
          return 2;
        }
        c.methods.push_back(*m);
      }
    }
    else if (a == "--max-iterations") c.max_iterations = std::stoi(next());
    else if (a == "--function-tolerance") c.function_tolerance = std::stod(next());
    else {
      std::cerr << "usage: posegraph_bench [--data DIR] [--files a,b] [--inits chordal,file] [--methods ours-amd,ceres] [--repeats 3] [--threads N]"
                   " [--max-iterations 100] [--function-tolerance 1e-8]\n";
      return 2;
    }
  }
  for (const std::string& init : c.inits) {
    if (!initializationFromName(init)) {
      std::cerr << "unknown init '" << init << "' (file, odometry, chordal)\n";
      return 2;
    }
  }
  if (!fs::exists(c.data / "reference_values.csv")) {
    std::cerr << "posegraph_bench: " << c.data << " has no reference_values.csv (the shared posegraph data)\n";
    return 1;
  }
  const auto refs = readReferences(c.data / "reference_values.csv");
  if (c.files.empty()) {
    for (const auto& entry : fs::directory_iterator(c.data)) {
      const std::string name = entry.path().filename().string();
      if (refs.count(name)) c.files.push_back(name);
    }
    std::sort(c.files.begin(), c.files.end());
  }
  std::printf("data=%s\nrepeats=%d (median time)\nthreads=%d (0 = all: %u)\nmax_iterations=%d\nfunction_tolerance=%g\n",
              c.data.c_str(), c.repeats, c.threads, std::thread::hardware_concurrency(), c.max_iterations, c.function_tolerance);
  std::printf("ceres=2.1 LM SPARSE_NORMAL_CHOLESKY SUITE_SPARSE, EigenQuaternionManifold, autodiff g2o-convention residual\n");
  std::printf("ours=LM quaternion parameterization, block normal equations, symbolic factorization reused\n");
  std::printf("wall / cpu = solver wall time / CPU time (user+sys, all threads), both including their preprocessing,\n"
              "  not file reading or initialization; ratio = ours / ceres (medians)\n");
  std::printf("chi2 / f evaluated by our evaluators for both; best = g2o_chi2_best_known; f* = fstar_sesync_recomputed\n\n");
  std::printf("%-22s %6s %6s %-8s %-12s %12s %12s %12s %9s %10s %10s %8s %8s %7s %8s %8s %7s %7s %s\n", "file", "poses", "edges",
              "init", "method", "chi2", "ceres chi2", "best chi2", "chi2/best", "f", "f*", "wall s", "ceres s", "ratio",
              "cpu s", "ceres s", "ratio", "peak MB", "termination");
  const std::vector<Method>& methods = c.methods;
  for (const std::string& file : c.files) {
    const Reference ref = refs.count(file) ? refs.at(file) : Reference{};
    for (const std::string& init : c.inits) {
      std::map<Method, RunReport> best;
      std::map<Method, std::vector<double>> times, cpu_times;
      for (Method m : methods) {
        for (int k = 0; k < c.repeats; ++k) {
          const RunReport r = runInChild(c, file, init, m);
          if (!r.ok) {
            best[m] = r;
            break;
          }
          times[m].push_back(r.seconds);
          cpu_times[m].push_back(r.cpu_seconds);
          if (k == 0 || r.max_rss_kb > best[m].max_rss_kb) best[m] = r;
        }
      }
      const auto median = [&](Method m, bool cpu = false) {
        std::vector<double> t = cpu ? cpu_times[m] : times[m];
        if (t.empty()) return 0.0;
        std::sort(t.begin(), t.end());
        return t[t.size() / 2];
      };
      const RunReport& ceres = best[Method::Ceres];
      const double ceres_time = median(Method::Ceres);
      const double ceres_cpu = median(Method::Ceres, true);
      for (Method m : methods) {
        const RunReport& r = best[m];
        if (!r.ok) {
          std::printf("%-22s %-8s %-12s %s\n", file.c_str(), init.c_str(), methodName(m), r.termination);
          continue;
        }
        const double t = median(m), cpu = median(m, true);
        std::printf("%-22s %6zu %6zu %-8s %-12s %12.6f %12.6f %12.6f %9.6f %10.6g %10.6g %8.3f %8.3f %7.3f %8.3f %8.3f %7.3f %7.1f %s (%d it)\n",
                    file.c_str(), r.poses, r.edges, r.init_used, methodName(m), r.chi2, ceres.ok ? ceres.chi2 : 0.0,
                    ref.best_chi2, ref.best_chi2 > 0 ? r.chi2 / ref.best_chi2 : 0.0, r.f, ref.fstar, t, ceres_time,
                    ceres_time > 0 ? t / ceres_time : 0.0, cpu, ceres_cpu, ceres_cpu > 0 ? cpu / ceres_cpu : 0.0,
                    r.max_rss_kb / 1024.0, r.termination, r.iterations);
      }
      std::fflush(stdout);
    }
  }
  return 0;
}
