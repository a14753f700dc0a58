#pragma once
// What an optimization did (Ceres' Solver::Summary in spirit): costs, iterations, where the time
// went, why it stopped, what actually ran (threads and linear solver given vs used).
#include <string>
#include <vector>

#include "mapstation/common/run_summary.hpp"
#include "mapstation/posegraph/graph.hpp"
#include "mapstation/posegraph/options.hpp"

namespace mapstation::posegraph {

enum class TerminationType {
  NotRun,              // optimize() was not called / failed before the first iteration
  FunctionTolerance,   // converged: relative cost decrease below function_tolerance
  GradientTolerance,   // converged
  StepTolerance,       // converged
  NoEdges,             // nothing to optimize (converged trivially)
  MaxIterations,       // usable, not converged
  LambdaOverflow,      // no step reduced the cost any more; usable, not converged
  UserAbort,           // the callback asked to stop; the values are the last accepted ones
  UserSuccess,         // the callback asked to stop and called the result good
  Failure,             // numerical failure (non-finite cost, factorization error)
};
const char* terminationName(TerminationType type);

struct IterationSummary {
  int iteration = 0;
  double cost = 0.0;             // cost after the iteration (the old one when the step was rejected)
  double cost_change = 0.0;      // old - new when accepted, 0 otherwise
  double gradient_max_norm = 0.0;
  double step_norm = 0.0;
  double lambda = 0.0;
  double relative_decrease = 0.0;  // rho = actual / predicted decrease
  bool step_accepted = false;
  double iteration_seconds = 0.0;
  double cumulative_seconds = 0.0;
};

struct Suspect {
  std::size_t edge = 0;  // index into Graph::edges3 / edges2
  VertexId from = 0, to = 0;
  double chi2 = 0.0;     // e' Omega e at the solution
};

struct Summary {
  TerminationType termination = TerminationType::NotRun;
  std::string message = "optimize was not called";
  double initial_cost = 0.0, final_cost = 0.0;  // robust cost sum rho(e' Omega e)
  double initial_chi2 = 0.0, final_chi2 = 0.0;  // sum e' Omega e (g2o's chi2), kernels ignored
  int iterations = 0, successful_steps = 0, unsuccessful_steps = 0;
  int max_iterations = 0;  // given (options.max_iterations); `iterations` is what ran
  std::vector<IterationSummary> iteration_log;

  // Seconds per phase.
  double preprocess_seconds = 0.0;  // checks, index, sparsity pattern, symbolic factorization
  double linearize_seconds = 0.0;   // Jacobians and per-edge blocks
  double assemble_seconds = 0.0;    // gathering blocks into the sparse matrix
  double factorize_seconds = 0.0;   // numeric Cholesky + solve
  double evaluate_seconds = 0.0;    // cost of trial steps
  double total_seconds = 0.0;

  int threads_given = 0, threads_used = 0;
  LinearSolverType linear_solver_given = LinearSolverType::Auto;
  LinearSolverType linear_solver_used = LinearSolverType::Auto;  // Auto only when nothing was solved
  Parameterization parameterization = Parameterization::Quaternion;
  RobustKernel robust;
  double factor_flops_per_nonzero = 0.0;  // CHOLMOD's analysis (0 when it did not run)

  std::size_t vertices = 0, free_vertices = 0, edges = 0, priors = 0;
  std::size_t non_pd_information = 0;  // edges/priors whose information was projected
  std::size_t anchored_components = 0;  // components whose first vertex was fixed by us
  std::vector<std::string> warnings;
  std::vector<Suspect> suspects;  // largest chi2 first

  bool converged() const;
  bool usable() const;  // false only for NotRun / Failure
  std::string briefReport() const;  // one line
  std::string fullReport() const;   // several lines, like Ceres' FullReport
  // The shared vocabulary: status from the termination, iterations max_iterations vs run,
  // threads given vs used, the phases' seconds.
  common::RunSummary run() const;
};

}  // namespace mapstation::posegraph
