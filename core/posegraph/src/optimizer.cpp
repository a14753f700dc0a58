#include "mapstation/posegraph/optimizer.hpp"

#include <tbb/global_control.h>
#include <tbb/info.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <unordered_map>

#include "block_normal_equations.hpp"
#include "graph_problem.hpp"
#include "levenberg_marquardt.hpp"
#include "mapstation/posegraph/cost.hpp"
#include "mapstation/posegraph/information.hpp"

namespace mapstation::posegraph {
namespace {

using Clock = std::chrono::steady_clock;
using detail::Factor2;
using detail::Factor3;
using detail::VertexLayout;

std::string edgeName(VertexId from, VertexId to) {
  return "edge " + std::to_string(from) + " -> " + std::to_string(to);
}

// Union-find over vertex positions, to find components without an anchor (gauge freedom).
struct Components {
  std::vector<int> parent;
  explicit Components(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  int find(int v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
  }
  void join(int a, int b) { parent[find(a)] = find(b); }
};

// The information as the optimizer uses it: checked for finiteness and projected when not PD.
template <int N>
Eigen::Matrix<double, N, N> usableInformation(const Eigen::Matrix<double, N, N>& information, const std::string& what,
                                              const OptimizerOptions& options, Summary& summary) {
  if (!information.allFinite()) throw std::invalid_argument(what + ": the information matrix is not finite");
  if (isPositiveDefinite<N>(information, options.min_information_eigen_ratio)) {
    return 0.5 * (information + information.transpose());
  }
  ++summary.non_pd_information;
  return nearestPositiveDefinite<N>(information, options.min_information_eigen_ratio);
}

bool isFinitePose(const Pose3& T) { return T.matrix().allFinite(); }
bool isFinitePose(const Pose2& T) { return T.isFinite(); }

// The factors of the edges, then of the priors: positions, free indices, checked information,
// the kernel (the edge's own, else the run's) and the inverse measurement.
template <class FactorT, int N, class Edges, class Priors>
std::vector<FactorT> makeFactors(const Edges& edges, const Priors& priors, const std::unordered_map<VertexId, int>& position,
                                 const VertexLayout& layout, const OptimizerOptions& options, Summary& summary) {
  std::vector<FactorT> factors;
  factors.reserve(edges.size() + priors.size());
  for (const auto& e : edges) {
    if (!isFinitePose(e.measurement)) throw std::invalid_argument(edgeName(e.from, e.to) + ": the measurement is not finite");
    FactorT f;
    f.vi = position.at(e.from);
    f.vj = position.at(e.to);
    f.fi = layout.free_index[f.vi];
    f.fj = layout.free_index[f.vj];
    f.omega = usableInformation<N>(e.information, edgeName(e.from, e.to), options, summary);
    f.kernel = e.kernel ? *e.kernel : options.robust;
    f.Z_inv = e.measurement.inverse();
    factors.push_back(f);
  }
  for (const auto& p : priors) {
    if (!isFinitePose(p.measurement)) throw std::invalid_argument("prior on " + std::to_string(p.id) + ": the measurement is not finite");
    FactorT f;
    f.vj = position.at(p.id);
    f.fj = layout.free_index[f.vj];
    f.omega = usableInformation<N>(p.information, "prior on " + std::to_string(p.id), options, summary);
    f.kernel = options.robust;
    f.Z_inv = p.measurement.inverse();
    factors.push_back(f);
  }
  return factors;
}

template <class Map>
void requireFinite(const Map& poses) {
  for (const auto& [id, pose] : poses) {
    if (!isFinitePose(pose)) throw std::invalid_argument("the initial pose of vertex " + std::to_string(id) + " is not finite");
  }
}

// The vertex layout: positions in id order, fixed flags (plus the anchors chosen for
// unanchored components), free indices.
VertexLayout makeLayout(const Graph& graph, const std::vector<std::pair<VertexId, VertexId>>& links,
                        const std::vector<VertexId>& prior_ids, const OptimizerOptions& options, Summary& summary,
                        std::unordered_map<VertexId, int>& position) {
  VertexLayout layout;
  std::vector<bool> fixed;
  for (const auto& [id, is_fixed] : graph.vertices) {
    position[id] = static_cast<int>(layout.ids.size());
    layout.ids.push_back(id);
    fixed.push_back(is_fixed);
  }
  Components components(layout.ids.size());
  for (const auto& [a, b] : links) components.join(position.at(a), position.at(b));
  std::vector<bool> anchored(layout.ids.size(), false);
  for (std::size_t v = 0; v < fixed.size(); ++v) {
    if (fixed[v]) anchored[components.find(static_cast<int>(v))] = true;
  }
  for (VertexId id : prior_ids) anchored[components.find(position.at(id))] = true;
  // Positions run in id order, so the first vertex met in a component is its lowest id.
  for (std::size_t v = 0; v < fixed.size(); ++v) {
    const int root = components.find(static_cast<int>(v));
    if (anchored[root]) continue;
    anchored[root] = true;
    if (options.fix_unanchored_components) {
      fixed[v] = true;
      ++summary.anchored_components;
    } else {
      summary.warnings.push_back("the component of vertex " + std::to_string(layout.ids[v]) +
                                 " has no fixed vertex or prior (gauge freedom; damping keeps it solvable)");
    }
  }
  if (summary.anchored_components > 0 && graph.fixedCount() > 0) {
    summary.warnings.push_back(std::to_string(summary.anchored_components) +
                               " component(s) without a fixed vertex or prior: fixed their first vertex");
  }
  layout.free_index.assign(layout.ids.size(), -1);
  for (std::size_t v = 0; v < fixed.size(); ++v) {
    if (!fixed[v]) layout.free_index[v] = layout.free_count++;
  }
  return layout;
}

double suspectThreshold(const OptimizerOptions& options, int dimension) {
  if (options.suspect_chi2 > 0.0) return options.suspect_chi2;
  return dimension == 3 ? 22.458 : 16.266;  // chi2 99.9 % quantiles, 6 and 3 degrees of freedom
}

}  // namespace

OptimizationResult optimize(const Graph& graph, const Values& initial, const OptimizerOptions& options,
                            common::Progress* progress) {
  const auto start = Clock::now();
  if (const std::string problem = options.validate(); !problem.empty()) {
    throw std::invalid_argument("posegraph options: " + problem);
  }
  if (graph.dimension != 2 && graph.dimension != 3) throw std::invalid_argument("the graph dimension must be 2 or 3");
  const bool se3 = graph.dimension == 3;

  OptimizationResult result;
  Summary& summary = result.summary;
  summary.parameterization = options.parameterization;
  summary.robust = options.robust;
  summary.linear_solver_given = summary.linear_solver_used = options.linear_solver;
  summary.threads_given = options.threads;
  summary.max_iterations = options.max_iterations;
  const int threads = options.threads > 0 ? options.threads : tbb::info::default_concurrency();
  tbb::task_arena arena(threads);
  summary.threads_used = arena.max_concurrency();
  summary.vertices = graph.vertices.size();
  summary.edges = graph.edgeCount();
  summary.priors = se3 ? graph.priors3.size() : graph.priors2.size();

  // Every vertex needs a pose in the initial values, and every edge two distinct known ends.
  for (const auto& [id, fixed] : graph.vertices) {
    if (se3 ? !initial.poses3.count(id) : !initial.poses2.count(id)) {
      throw std::invalid_argument("the initial values have no pose for vertex " + std::to_string(id));
    }
  }
  if (se3) requireFinite(initial.poses3);
  else requireFinite(initial.poses2);
  std::vector<std::pair<VertexId, VertexId>> links;
  std::vector<VertexId> prior_ids;
  const auto checkEnds = [&](VertexId from, VertexId to) {
    if (from == to) throw std::invalid_argument(edgeName(from, to) + " joins a vertex to itself");
    if (!graph.vertices.count(from) || !graph.vertices.count(to)) {
      throw std::invalid_argument(edgeName(from, to) + " names a vertex the graph does not have");
    }
    links.emplace_back(from, to);
  };
  if (se3) {
    for (const Edge3& e : graph.edges3) checkEnds(e.from, e.to);
    for (const Prior3& p : graph.priors3) prior_ids.push_back(p.id);
  } else {
    for (const Edge2& e : graph.edges2) checkEnds(e.from, e.to);
    for (const Prior2& p : graph.priors2) prior_ids.push_back(p.id);
  }
  for (VertexId id : prior_ids) {
    if (!graph.vertices.count(id)) throw std::invalid_argument("a prior names vertex " + std::to_string(id) + " the graph does not have");
  }

  std::unordered_map<VertexId, int> position;
  const VertexLayout layout = makeLayout(graph, links, prior_ids, options, summary, position);
  summary.free_vertices = static_cast<std::size_t>(layout.free_count);

  std::unique_ptr<detail::LeastSquaresProblem> problem;
  std::vector<std::pair<int, int>> ends;
  arena.execute([&] {
    if (se3) {
      std::vector<Factor3> factors = makeFactors<Factor3, 6>(graph.edges3, graph.priors3, position, layout, options, summary);
      std::vector<Pose3> poses;
      for (VertexId id : layout.ids) poses.push_back(initial.poses3.at(id));
      ends = detail::factorEnds(factors);
      problem = detail::makeProblemSE3(layout, std::move(factors), std::move(poses), options.parameterization);
    } else {
      std::vector<Factor2> factors = makeFactors<Factor2, 3>(graph.edges2, graph.priors2, position, layout, options, summary);
      std::vector<Pose2> poses;
      for (VertexId id : layout.ids) poses.push_back(initial.poses2.at(id));
      ends = detail::factorEnds(factors);
      problem = detail::makeProblemSE2(layout, std::move(factors), std::move(poses));
    }
  });
  if (summary.non_pd_information > 0) {
    summary.warnings.push_back(std::to_string(summary.non_pd_information) +
                               " information matrices were not positive definite; projected to the nearest "
                               "positive definite matrix");
  }

  if (layout.free_count == 0 || ends.empty()) {
    double chi2 = 0.0;
    summary.initial_cost = summary.final_cost = problem->cost(&chi2);
    summary.initial_chi2 = summary.final_chi2 = chi2;
    summary.termination = TerminationType::NoEdges;
    summary.message = layout.free_count == 0 ? "every vertex is fixed: nothing to optimize" : "the graph has no edges";
    summary.preprocess_seconds = std::chrono::duration<double>(Clock::now() - start).count();
  } else {
    arena.execute([&] {
      detail::BlockNormalEquations equations(se3 ? 6 : 3, layout.free_count, ends, options.linear_solver, options.ordering);
      summary.preprocess_seconds = std::chrono::duration<double>(Clock::now() - start).count();
      detail::runLevenbergMarquardt(*problem, equations, options, progress, summary);
    });
  }

  if (se3) {
    const std::vector<Pose3> poses = detail::posesSE3(*problem);
    for (std::size_t v = 0; v < poses.size(); ++v) result.values.poses3.emplace(layout.ids[v], poses[v]);
  } else {
    const std::vector<Pose2> poses = detail::posesSE2(*problem);
    for (std::size_t v = 0; v < poses.size(); ++v) result.values.poses2.emplace(layout.ids[v], poses[v]);
  }
  // Suspect edges: chi2 far beyond what the edge's own noise explains at the solution.
  const std::vector<double> chi2 = edgeChi2(graph, result.values);
  const double threshold = suspectThreshold(options, graph.dimension);
  for (std::size_t k = 0; k < chi2.size(); ++k) {
    if (chi2[k] > threshold) {
      const VertexId from = se3 ? graph.edges3[k].from : graph.edges2[k].from;
      const VertexId to = se3 ? graph.edges3[k].to : graph.edges2[k].to;
      summary.suspects.push_back({k, from, to, chi2[k]});
    }
  }
  std::sort(summary.suspects.begin(), summary.suspects.end(),
            [](const Suspect& a, const Suspect& b) { return a.chi2 > b.chi2; });
  summary.total_seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return result;
}

}  // namespace mapstation::posegraph
