#include "mapstation/refine/multiview_ndt.hpp"

#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <Eigen/Eigenvalues>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <stdexcept>

#include "mapstation/geometry/rotation.hpp"
#include "mapstation/refine/bucket_grid.hpp"
#include "mapstation/refine/point_to_bucket.hpp"
#include "mapstation/refine/relative_pose_residual.hpp"

namespace mapstation::refine {
namespace {

using Clock = std::chrono::steady_clock;
using geometry::Vector6d;

double secondsSince(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

// The normal equations of one scan's point terms (its own 6x6 block: a bucket's mean is held
// fixed within an iteration, so a point term involves only its scan's pose).
struct ScanSystem {
  Matrix6d H = Matrix6d::Zero();
  Vector6d g = Vector6d::Zero();
  double cost = 0.0;
  std::size_t points = 0;
};

// Cauchy: rho(s) = c^2 ln(1 + s / c^2) on the squared Mahalanobis distance s; rho'(s) weighs the
// point in the normal equations (iteratively reweighted least squares).
struct Kernel {
  double c2 = 0.0;  // 0 = plain least squares
  double cost(double s) const { return c2 > 0.0 ? c2 * std::log1p(s / c2) : s; }
  double weight(double s) const { return c2 > 0.0 ? 1.0 / (1.0 + s / c2) : 1.0; }
};

// The point terms of one scan (point_to_bucket.hpp), cost and optionally normal equations.
ScanSystem scanTerms(const std::vector<Eigen::Vector3d>& points, const Pose3& pose,
                     const std::vector<std::int32_t>& assignment, const std::vector<BucketGaussian>& gaussians,
                     const Kernel& kernel, bool linearize) {
  ScanSystem sys;
  const Eigen::Matrix3d R = pose.linear();
  const Eigen::Vector3d t = pose.translation();
  for (std::size_t k = 0; k < points.size(); ++k) {
    const std::int32_t a = assignment[k];
    if (a < 0) continue;
    const BucketGaussian& b = gaussians[a];
    const Eigen::Vector3d w = R * points[k] + t;
    const Eigen::Vector3d e = w - b.mean;
    const Eigen::Vector3d We = b.information * e;
    const double s = e.dot(We);
    sys.cost += kernel.cost(s);
    ++sys.points;
    if (!linearize) continue;
    const double weight = kernel.weight(s);
    const Matrix36d J = pointToBucketJacobian(w);
    const Matrix36d WJ = weight * (b.information * J);
    sys.H.noalias() += J.transpose() * WJ;
    sys.g.noalias() += J.transpose() * (weight * We);
  }
  return sys;
}

void checkProblem(const RefineProblem& problem) {
  const std::size_t n = problem.scans.size();
  if (problem.poses.size() != n) {
    throw std::invalid_argument("refine problem: " + std::to_string(n) + " scans but " +
                                std::to_string(problem.poses.size()) + " poses");
  }
  if (n == 0) throw std::invalid_argument("refine problem: no scans");
  if (problem.fixed_scan >= n) throw std::invalid_argument("refine problem: fixed_scan is not a scan index");
  for (std::size_t i = 0; i < n; ++i) {
    if (!geometry::isValidPose(problem.poses[i], 1e-5)) {
      throw std::invalid_argument("refine problem: pose " + std::to_string(i) + " is not a finite rigid transform");
    }
    if (problem.scans[i].size() >= (std::size_t{1} << 32)) {
      throw std::invalid_argument("refine problem: scan " + std::to_string(i) + " has too many points");
    }
    for (const auto& p : problem.scans[i]) {
      if (!p.allFinite()) throw std::invalid_argument("refine problem: scan " + std::to_string(i) + " has a non-finite point");
    }
  }
  for (std::size_t k = 0; k < problem.priors.size(); ++k) {
    const auto& prior = problem.priors[k];
    if (prior.from >= n || prior.to >= n || prior.from == prior.to) {
      throw std::invalid_argument("refine problem: prior " + std::to_string(k) + " joins scans " +
                                  std::to_string(prior.from) + " and " + std::to_string(prior.to) +
                                  ", not two different scans of the problem");
    }
    const Eigen::SelfAdjointEigenSolver<Matrix6d> eig(0.5 * (prior.information + prior.information.transpose()));
    if (!prior.information.allFinite() || eig.eigenvalues()[0] < -1e-9 * std::max(1.0, eig.eigenvalues()[5]) ||
        !geometry::isValidPose(prior.measurement, 1e-5)) {
      throw std::invalid_argument("refine problem: prior " + std::to_string(k) +
                                  " needs a rigid measurement and a symmetric positive semi-definite information");
    }
  }
}

double priorCost(const std::vector<RelativePosePrior>& priors, const std::vector<Pose3>& poses) {
  double cost = 0.0;
  for (const auto& p : priors) {
    const Vector6d r = relativePoseResidual(poses[p.from], poses[p.to], p.measurement);
    cost += r.dot(p.information * r);
  }
  return cost;
}

// Everything one iteration needs to try LM steps with different damping.
struct NormalEquations {
  std::vector<Matrix6d> diagonal;                            // per scan
  std::vector<Vector6d> gradient;                            // per scan
  std::map<std::pair<std::size_t, std::size_t>, Matrix6d> off;  // (i < j) blocks from priors
};

// Index of scan i's first variable.
std::ptrdiff_t variableOf(std::size_t i) { return static_cast<std::ptrdiff_t>(6 * i); }

// Solves (H + lambda D) delta = -g with D = diag(H) (Marquardt); false when the factorization fails.
// Every pose is a variable here: with the bucket means held fixed the system has no gauge freedom
// (refinePoses puts the fixed scan back afterwards, see there).
bool solveStep(const NormalEquations& eq, double lambda, std::vector<Vector6d>& delta) {
  const std::size_t n = eq.diagonal.size();
  const auto dim = static_cast<Eigen::Index>(6 * n);
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(36 * n + 72 * eq.off.size());
  Eigen::VectorXd rhs(dim);
  for (std::size_t i = 0; i < n; ++i) {
    const std::ptrdiff_t v = variableOf(i);
    // A scan with no term at all (no points in shared buckets, no prior) stays where it is.
    const bool idle = eq.diagonal[i].diagonal().maxCoeff() <= 0.0;
    for (int r = 0; r < 6; ++r) {
      for (int c = 0; c < 6; ++c) {
        double value = idle && r == c ? 1.0 : eq.diagonal[i](r, c);
        if (r == c) value += lambda * std::max(value, 1e-6);
        triplets.emplace_back(v + r, v + c, value);
      }
    }
    rhs.segment<6>(v) = -eq.gradient[i];
  }
  for (const auto& [ij, block] : eq.off) {
    const std::ptrdiff_t vi = variableOf(ij.first), vj = variableOf(ij.second);
    for (int r = 0; r < 6; ++r) {
      for (int c = 0; c < 6; ++c) {
        triplets.emplace_back(vi + r, vj + c, block(r, c));
        triplets.emplace_back(vj + c, vi + r, block(r, c));
      }
    }
  }
  Eigen::SparseMatrix<double> A(dim, dim);
  A.setFromTriplets(triplets.begin(), triplets.end());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(A);
  if (solver.info() != Eigen::Success) return false;
  const Eigen::VectorXd x = solver.solve(rhs);
  if (solver.info() != Eigen::Success || !x.allFinite()) return false;
  delta.assign(n, Vector6d::Zero());
  for (std::size_t i = 0; i < n; ++i) delta[i] = x.segment<6>(variableOf(i));
  return true;
}

// The solver-neutral view of an iteration for the Progress (step_size: the largest translation
// of a scan, metres); the text is the one the refine step showed before iterations were data.
common::Iteration toIteration(const RefineIteration& report) {
  common::Iteration out;
  out.solver = "refine";
  out.iteration = report.iteration;
  out.max_iterations = report.max_iterations;
  out.cost_before = report.cost_before;
  out.cost = report.cost_after;
  out.step_size = report.max_translation_step;
  out.lambda = report.lambda;
  out.step_accepted = report.accepted;
  out.seconds = report.seconds;
  out.fraction = static_cast<double>(report.iteration) / std::max(1, report.max_iterations);
  out.message = "iteration " + std::to_string(report.iteration) + " of " + std::to_string(report.max_iterations);
  return out;
}

}  // namespace

const char* refineTerminationName(RefineTermination termination) {
  switch (termination) {
    case RefineTermination::NotRun: return "not run";
    case RefineTermination::Converged: return "converged";
    case RefineTermination::NoDecrease: return "no decrease";
    case RefineTermination::MaxIterations: return "max iterations";
    case RefineTermination::Cancelled: return "cancelled";
    case RefineTermination::NoTerms: return "no terms";
  }
  return "unknown";
}

common::RunSummary RefineResult::run() const {
  common::RunSummary out;
  switch (termination) {
    case RefineTermination::NotRun: out.status = common::RunStatus::NotRun; break;
    case RefineTermination::Converged:
    case RefineTermination::NoDecrease: out.status = common::RunStatus::Converged; break;
    case RefineTermination::MaxIterations: out.status = common::RunStatus::Stopped; break;
    case RefineTermination::Cancelled: out.status = common::RunStatus::Cancelled; break;
    case RefineTermination::NoTerms: out.status = common::RunStatus::Failed; break;
  }
  out.termination = refineTerminationName(termination);
  out.message = message;
  out.iterations_given = max_iterations;
  out.iterations_used = iterations;
  out.threads_given = threads_given;
  out.threads_used = threads_used;
  out.seconds = seconds_total;
  out.phases = {{"buckets", seconds_buckets}, {"linearize", seconds_linearize}, {"solve", seconds_solve},
                {"evaluate", seconds_evaluate}};
  return out;
}

std::string RefineResult::summary() const {
  char line[320];
  std::snprintf(line, sizeof line,
                "multiview NDT: %s after %d iterations (%s), cost %.6g -> %.6g, %zu scans, %zu points, %.2f s on %d threads",
                converged ? "converged" : "not converged", iterations, refineTerminationName(termination), initial_cost,
                final_cost, poses.size(), total_points, seconds_total, threads_used);
  return line;
}

RefineResult refinePoses(const RefineProblem& problem, const RefineOptions& options, common::Progress* progress) {
  if (const std::string problem_text = options.validate(); !problem_text.empty()) {
    throw std::invalid_argument("refine option " + problem_text);
  }
  checkProblem(problem);
  const auto start = Clock::now();
  const std::size_t n = problem.scans.size();
  RefineResult result;
  result.poses = problem.poses;
  result.threads_given = options.threads;
  result.max_iterations = options.max_iterations;
  result.threads_used = options.threads > 0 ? options.threads : tbb::info::default_concurrency();
  for (const auto& s : problem.scans) result.total_points += s.size();
  if (n == 1) {
    result.converged = true;
    result.termination = RefineTermination::Converged;
    result.message = "one scan only: nothing to refine";
    return result;
  }
  const Kernel kernel{options.cauchy_scale * options.cauchy_scale};
  tbb::task_arena arena(result.threads_used);
  double lambda = options.initial_lambda;
  result.termination = RefineTermination::MaxIterations;
  result.message = "stopped at max_iterations";

  arena.execute([&] {
    for (int it = 1; it <= options.max_iterations; ++it) {
      const auto it_start = Clock::now();
      RefineIteration report;
      report.iteration = it;
      report.max_iterations = options.max_iterations;

      // 1. Buckets from the current poses.
      auto phase = Clock::now();
      const BucketGrid grid = buildBucketGrid(problem.scans, result.poses, options);
      result.partitions = grid.partitions;
      report.buckets = grid.gaussians.size();
      result.seconds_buckets += secondsSince(phase);

      // 2./3. Normal equations: point terms per scan in parallel, summed in scan order; priors.
      phase = Clock::now();
      std::vector<ScanSystem> systems(n);
      tbb::parallel_for(std::size_t{0}, n, [&](std::size_t s) {
        systems[s] = scanTerms(problem.scans[s], result.poses[s], grid.assignment[s], grid.gaussians, kernel, true);
      });
      NormalEquations eq;
      eq.diagonal.resize(n);
      eq.gradient.resize(n);
      double cost = 0.0;
      for (std::size_t s = 0; s < n; ++s) {
        eq.diagonal[s] = systems[s].H;
        eq.gradient[s] = systems[s].g;
        cost += systems[s].cost;
        report.points += systems[s].points;
      }
      for (const auto& p : problem.priors) {
        const RelativePoseLinearization lin = linearizeRelativePose(result.poses[p.from], result.poses[p.to], p.measurement);
        const Matrix6d OJf = p.information * lin.jacobian_from, OJt = p.information * lin.jacobian_to;
        eq.diagonal[p.from] += lin.jacobian_from.transpose() * OJf;
        eq.diagonal[p.to] += lin.jacobian_to.transpose() * OJt;
        eq.gradient[p.from] += lin.jacobian_from.transpose() * (p.information * lin.residual);
        eq.gradient[p.to] += lin.jacobian_to.transpose() * (p.information * lin.residual);
        const bool ordered = p.from < p.to;
        const Matrix6d cross = ordered ? Matrix6d(lin.jacobian_from.transpose() * OJt)
                                       : Matrix6d(lin.jacobian_to.transpose() * OJf);
        auto [entry, added] = eq.off.emplace(std::make_pair(std::min(p.from, p.to), std::max(p.from, p.to)), cross);
        if (!added) entry->second += cross;
        cost += lin.residual.dot(p.information * lin.residual);
      }
      result.seconds_linearize += secondsSince(phase);
      report.cost_before = cost;
      report.cost_after = cost;
      if (it == 1) result.initial_cost = cost;
      if (report.points == 0 && problem.priors.empty()) {
        result.termination = RefineTermination::NoTerms;
        result.message = "no bucket is shared by two scans and there are no priors: nothing ties the poses";
        result.final_cost = cost;
        report.seconds = secondsSince(it_start);
        result.history.push_back(report);
        result.iterations = it;
        return;
      }

      // 4. LM: try steps until one lowers this iteration's cost.
      std::vector<Pose3> candidate(n);
      std::vector<Vector6d> delta;
      for (int attempt = 0; attempt <= options.max_lambda_retries; ++attempt) {
        phase = Clock::now();
        const bool solved = solveStep(eq, lambda, delta);
        result.seconds_solve += secondsSince(phase);
        report.lambda = lambda;
        if (!solved) {
          lambda *= 10.0;
          continue;
        }
        for (std::size_t s = 0; s < n; ++s) candidate[s] = geometry::se3Exp(delta[s]) * result.poses[s];
        phase = Clock::now();
        std::vector<double> costs(n);
        tbb::parallel_for(std::size_t{0}, n, [&](std::size_t s) {
          costs[s] = scanTerms(problem.scans[s], candidate[s], grid.assignment[s], grid.gaussians, kernel, false).cost;
        });
        double new_cost = priorCost(problem.priors, candidate);
        for (double c : costs) new_cost += c;
        result.seconds_evaluate += secondsSince(phase);
        if (new_cost < cost) {
          report.accepted = true;
          report.cost_after = new_cost;
          // The gauge: move the whole map back so the fixed scan keeps its pose. Fixing it inside
          // the solve instead lets the others only crawl towards it, since the bucket means they
          // are pulled to contain their own points (the gap shrinks by about 1 - 1/scans per
          // iteration); a rigid motion of all poses changes neither the priors nor the map's shape.
          const Pose3 back = problem.poses[problem.fixed_scan] * candidate[problem.fixed_scan].inverse();
          for (auto& pose : candidate) pose = back * pose;
          candidate[problem.fixed_scan] = problem.poses[problem.fixed_scan];
          for (std::size_t s = 0; s < n; ++s) {
            report.max_translation_step = std::max(
                report.max_translation_step, (candidate[s].translation() - result.poses[s].translation()).norm());
            report.max_rotation_step = std::max(
                report.max_rotation_step,
                geometry::rotationAngle(candidate[s].linear() * result.poses[s].linear().transpose()));
          }
          result.poses = candidate;
          lambda = std::max(lambda / 10.0, 1e-12);
          break;
        }
        lambda *= 10.0;
      }
      report.seconds = secondsSince(it_start);
      result.history.push_back(report);
      result.iterations = it;
      result.final_cost = report.cost_after;
      const common::IterationAction answer =
          progress ? progress->iteration(toIteration(report)) : common::IterationAction::Continue;
      if (answer == common::IterationAction::Abort) {
        result.termination = RefineTermination::Cancelled;
        result.message = "stopped by the caller after iteration " + std::to_string(it);
        return;
      }
      if (answer == common::IterationAction::TerminateSuccessfully) {
        result.converged = true;
        result.termination = RefineTermination::Converged;
        result.message = "ended as converged by the caller after iteration " + std::to_string(it);
        return;
      }
      if (!report.accepted) {
        // Same poses give the same buckets next time: nothing more to gain.
        result.converged = true;
        result.termination = RefineTermination::NoDecrease;
        result.message = "no step lowered the cost (a minimum of the current buckets)";
        return;
      }
      if (report.max_translation_step <= options.convergence_translation &&
          report.max_rotation_step <= options.convergence_rotation) {
        result.converged = true;
        result.termination = RefineTermination::Converged;
        result.message = "the last step moved no scan more than the convergence thresholds";
        return;
      }
    }
  });
  result.seconds_total = secondsSince(start);
  return result;
}

}  // namespace mapstation::refine
