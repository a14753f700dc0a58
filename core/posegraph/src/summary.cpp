#include "mapstation/posegraph/summary.hpp"

#include <cstdio>

namespace mapstation::posegraph {

const char* terminationName(TerminationType type) {
  switch (type) {
    case TerminationType::NotRun: return "not-run";
    case TerminationType::FunctionTolerance: return "function-tolerance";
    case TerminationType::GradientTolerance: return "gradient-tolerance";
    case TerminationType::StepTolerance: return "step-tolerance";
    case TerminationType::NoEdges: return "no-edges";
    case TerminationType::MaxIterations: return "max-iterations";
    case TerminationType::LambdaOverflow: return "lambda-overflow";
    case TerminationType::UserAbort: return "user-abort";
    case TerminationType::UserSuccess: return "user-success";
    case TerminationType::Failure: return "failure";
  }
  return "not-run";
}

bool Summary::converged() const {
  return termination == TerminationType::FunctionTolerance || termination == TerminationType::GradientTolerance ||
         termination == TerminationType::StepTolerance || termination == TerminationType::NoEdges ||
         termination == TerminationType::UserSuccess;
}

bool Summary::usable() const { return termination != TerminationType::NotRun && termination != TerminationType::Failure; }

common::RunSummary Summary::run() const {
  common::RunSummary out;
  switch (termination) {
    case TerminationType::NotRun: out.status = common::RunStatus::NotRun; break;
    case TerminationType::MaxIterations:
    case TerminationType::LambdaOverflow: out.status = common::RunStatus::Stopped; break;
    case TerminationType::UserAbort: out.status = common::RunStatus::Cancelled; break;
    case TerminationType::Failure: out.status = common::RunStatus::Failed; break;
    default: out.status = converged() ? common::RunStatus::Converged : common::RunStatus::Stopped; break;
  }
  out.termination = terminationName(termination);
  out.message = message;
  out.iterations_given = max_iterations;
  out.iterations_used = iterations;
  out.threads_given = threads_given;
  out.threads_used = threads_used;
  out.seconds = total_seconds;
  out.phases = {{"preprocess", preprocess_seconds}, {"linearize", linearize_seconds}, {"assemble", assemble_seconds},
                {"factorize", factorize_seconds},   {"evaluate", evaluate_seconds}};
  return out;
}

std::string Summary::briefReport() const {
  char text[512];
  std::snprintf(text, sizeof text,
                "%s: chi2 %.10g -> %.10g, cost %.10g -> %.10g, %d iterations (%d accepted), %.3f s, %s, %s, %d threads",
                terminationName(termination), initial_chi2, final_chi2, initial_cost, final_cost, iterations,
                successful_steps, total_seconds, parameterizationName(parameterization),
                linearSolverName(linear_solver_used), threads_used);
  return text;
}

std::string Summary::fullReport() const {
  std::string out;
  char line[512];
  const auto add = [&](const char* fmt, auto... args) {
    std::snprintf(line, sizeof line, fmt, args...);
    out += line;
  };
  add("%-26s %zu (%zu free), %zu edges, %zu priors\n", "vertices", vertices, free_vertices, edges, priors);
  add("%-26s %s\n", "parameterization", parameterizationName(parameterization));
  add("%-26s %s (scale %g)\n", "robust kernel", robustKernelName(robust.type), robust.scale);
  add("%-26s %s / %s (CHOLMOD flops per factor nonzero %.0f)\n", "linear solver given/used", linearSolverName(linear_solver_given),
      linearSolverName(linear_solver_used), factor_flops_per_nonzero);
  add("%-26s %d / %d\n", "threads given/used", threads_given, threads_used);
  add("%-26s %.10g -> %.10g\n", "chi2 (g2o)", initial_chi2, final_chi2);
  add("%-26s %.10g -> %.10g\n", "robust cost", initial_cost, final_cost);
  add("%-26s %d (%d accepted, %d rejected)\n", "iterations", iterations, successful_steps, unsuccessful_steps);
  add("%-26s preprocess %.4f, linearize %.4f, assemble %.4f, factorize+solve %.4f, evaluate %.4f, total %.4f\n",
      "time (s)", preprocess_seconds, linearize_seconds, assemble_seconds, factorize_seconds, evaluate_seconds,
      total_seconds);
  add("%-26s %zu\n", "non-PD information fixed", non_pd_information);
  add("%-26s %zu\n", "suspect edges", suspects.size());
  for (const std::string& w : warnings) out += "warning: " + w + "\n";
  add("%-26s %s: %s\n", "termination", terminationName(termination), message.c_str());
  return out;
}

}  // namespace mapstation::posegraph
