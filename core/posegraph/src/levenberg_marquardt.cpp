#include "levenberg_marquardt.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

namespace mapstation::posegraph::detail {
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

std::string format(const char* fmt, double a, double b = 0.0) {
  char text[200];
  std::snprintf(text, sizeof text, fmt, a, b);
  return text;
}

// The solver-neutral view of an iteration for the Progress; the text is the one the GUI and the
// console showed before the iterations were data ("iteration N, chi2 X", X the robust cost).
common::Iteration toIteration(const IterationSummary& it, double cost_before, const OptimizerOptions& options) {
  common::Iteration out;
  out.solver = "posegraph";
  out.iteration = it.iteration;
  out.max_iterations = options.max_iterations;
  out.cost_before = cost_before;
  out.cost = it.cost;
  out.step_size = it.step_norm;
  out.lambda = it.lambda;
  out.step_accepted = it.step_accepted;
  out.seconds = it.iteration_seconds;
  out.fraction = static_cast<double>(it.iteration) / std::max(1, options.max_iterations);
  out.message = "iteration " + std::to_string(it.iteration) + ", chi2 " + std::to_string(it.cost);
  return out;
}

}  // namespace

void runLevenbergMarquardt(LeastSquaresProblem& problem, BlockNormalEquations& equations,
                           const OptimizerOptions& options, common::Progress* progress, Summary& summary) {
  const auto start = Clock::now();
  summary.linear_solver_used = equations.solverUsed();
  summary.factor_flops_per_nonzero = equations.flopsPerNonzero();
  auto t = Clock::now();
  double chi2 = 0.0;
  double cost = problem.cost(&chi2);
  summary.evaluate_seconds += since(t);
  summary.initial_cost = summary.final_cost = cost;
  summary.initial_chi2 = summary.final_chi2 = chi2;
  if (!std::isfinite(cost)) {
    summary.termination = TerminationType::Failure;
    summary.message = "the initial cost is not finite";
    return;
  }

  const auto relinearize = [&]() {
    auto t0 = Clock::now();
    problem.linearize(equations);
    summary.linearize_seconds += since(t0);
    t0 = Clock::now();
    equations.assemble();
    summary.assemble_seconds += since(t0);
    return equations.gradient().lpNorm<Eigen::Infinity>();
  };

  double lambda = options.initial_lambda;
  double nu = 2.0;
  int rejections = 0;
  double gradient_norm = relinearize();
  if (gradient_norm <= options.gradient_tolerance * std::max(1.0, cost)) {
    summary.termination = TerminationType::GradientTolerance;
    summary.message = format("gradient max norm %.3g at the start is below the tolerance", gradient_norm);
    return;
  }
  Eigen::VectorXd dx;
  summary.termination = TerminationType::MaxIterations;
  summary.message = "reached max_iterations = " + std::to_string(options.max_iterations);
  for (int iteration = 1; iteration <= options.max_iterations; ++iteration) {
    const auto iteration_start = Clock::now();
    IterationSummary it;
    it.iteration = iteration;
    const double cost_at_start = cost;
    summary.iterations = iteration;

    t = Clock::now();
    const bool solved = equations.solve(lambda, options.min_diagonal, options.max_diagonal, dx);
    summary.factorize_seconds += since(t);
    bool stop = false;
    if (solved) {
      it.step_norm = dx.norm();
      if (it.step_norm <= options.step_tolerance * (problem.stateNorm() + options.step_tolerance)) {
        summary.termination = TerminationType::StepTolerance;
        summary.message = format("step norm %.3g below step_tolerance", it.step_norm);
        stop = true;
      }
    }
    double new_cost = cost, new_chi2 = chi2;
    bool accepted = false;
    if (solved && !stop) {
      problem.save();
      problem.apply(dx);
      t = Clock::now();
      new_cost = problem.cost(&new_chi2);
      summary.evaluate_seconds += since(t);
      // Model decrease of F = sum rho: with (H + lambda D) dx = -g it is -g.dx + lambda dx' D dx
      // (F's gradient is 2g and its Gauss-Newton Hessian 2H).
      const Eigen::VectorXd& g = equations.gradient();
      const Eigen::VectorXd d =
          equations.diagonal().cwiseMax(options.min_diagonal).cwiseMin(options.max_diagonal);
      const double predicted = -g.dot(dx) + lambda * dx.cwiseProduct(d).dot(dx);
      const double actual = cost - new_cost;
      it.relative_decrease = predicted > 0.0 ? actual / predicted : 0.0;
      accepted = std::isfinite(new_cost) && actual > 0.0;
    }
    if (accepted) {
      const double relative = (cost - new_cost) / std::max(cost, 1e-300);
      it.cost_change = cost - new_cost;
      cost = new_cost;
      chi2 = new_chi2;
      ++summary.successful_steps;
      rejections = 0;
      const double r = it.relative_decrease;
      lambda *= std::max(1.0 / 3.0, 1.0 - std::pow(2.0 * std::min(r, 1.0) - 1.0, 3));
      lambda = std::max(lambda, 1e-15);
      nu = 2.0;
      if (relative < options.function_tolerance) {
        summary.termination = TerminationType::FunctionTolerance;
        summary.message = format("relative cost decrease %.3g below function_tolerance %.3g", relative,
                                 options.function_tolerance);
        stop = true;
      } else {
        gradient_norm = relinearize();
        if (gradient_norm <= options.gradient_tolerance * std::max(1.0, cost)) {
          summary.termination = TerminationType::GradientTolerance;
          summary.message = format("gradient max norm %.3g below gradient_tolerance", gradient_norm);
          stop = true;
        }
      }
    } else if (!stop) {
      if (solved) problem.restore();
      ++summary.unsuccessful_steps;
      ++rejections;
      lambda *= nu;
      nu *= 2.0;
      if (lambda > options.max_lambda || rejections > options.max_consecutive_rejections) {
        summary.termination = TerminationType::LambdaOverflow;
        summary.message = format("no step lowered the cost any more (lambda %.3g, %.0f rejections in a row)",
                                 lambda, rejections);
        stop = true;
      }
    }
    it.cost = cost;
    it.step_accepted = accepted;
    it.lambda = lambda;
    it.gradient_max_norm = gradient_norm;
    it.iteration_seconds = since(iteration_start);
    it.cumulative_seconds = since(start);
    summary.iteration_log.push_back(it);
    // Every iteration goes to the Progress, the last too (its cost is the final one); only an
    // iteration that did not stop the run by itself can be stopped by the answer.
    if (progress) {
      const common::IterationAction answer = progress->iteration(toIteration(it, cost_at_start, options));
      if (!stop && answer == common::IterationAction::Abort) {
        summary.termination = TerminationType::UserAbort;
        summary.message = "the callback aborted after iteration " + std::to_string(iteration);
        stop = true;
      } else if (!stop && answer == common::IterationAction::TerminateSuccessfully) {
        summary.termination = TerminationType::UserSuccess;
        summary.message = "the callback ended the run after iteration " + std::to_string(iteration);
        stop = true;
      }
    }
    if (stop) break;
  }
  summary.final_cost = cost;
  summary.final_chi2 = chi2;
}

}  // namespace mapstation::posegraph::detail
