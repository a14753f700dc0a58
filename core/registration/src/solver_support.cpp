#include "solver_support.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "mapstation/registration/local_geometry.hpp"

namespace mapstation::registration::detail {

bool startAlignment(const std::string& method, const geometry::Pose3& initial_guess, const std::string& options_problem,
                    RegistrationResult& result) {
  result.method = method;
  result.T_target_source = initial_guess;
  if (options_problem.empty()) return true;
  result.status = RegistrationStatus::InvalidOptions;
  result.message = options_problem;
  return false;
}

bool checkInputs(const std::vector<Eigen::Vector3d>& source, const std::vector<Eigen::Vector3d>& target,
                 std::size_t min_points, double min_thickness_ratio, RegistrationResult& result) {
  result.source_points = source.size();
  result.target_points = target.size();
  if (source.empty() || target.empty()) {
    result.status = RegistrationStatus::EmptyInput;
    result.message = std::string(source.empty() ? "the source" : "the target") + " cloud has no points";
    return false;
  }
  if (source.size() < min_points || target.size() < min_points) {
    const bool src = source.size() < min_points;
    result.status = RegistrationStatus::TooFewPoints;
    result.message = std::string(src ? "the source" : "the target") + " cloud has only " +
                     std::to_string(src ? source.size() : target.size()) + " points (at least " +
                     std::to_string(min_points) + " needed)";
    return false;
  }
  for (int which = 0; which < 2; ++which) {
    const Eigen::Vector3d e = principalExtents(which == 0 ? source : target);
    if (e(2) <= 0.0 || e(0) < min_thickness_ratio * e(2)) {
      result.status = RegistrationStatus::Degenerate;
      char text[200];
      std::snprintf(text, sizeof text,
                    "the %s cloud is a single plane or line (thickness %.4f m against an extent of %.3f m): "
                    "its motion within the plane is unobservable",
                    which == 0 ? "source" : "target", e(0), e(2));
      result.message = text;
      return false;
    }
  }
  return true;
}

double cloudRadius(const std::vector<Eigen::Vector3d>& points) {
  if (points.empty()) return 1.0;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : points) mean += p;
  mean /= static_cast<double>(points.size());
  double sum = 0.0;
  for (const auto& p : points) sum += (p - mean).squaredNorm();
  return std::max(1e-3, std::sqrt(sum / static_cast<double>(points.size())));
}

double conditionRatio(const geometry::Matrix6d& H, double radius) {
  geometry::Vector6d s;
  s << 1, 1, 1, 1 / radius, 1 / radius, 1 / radius;
  const geometry::Matrix6d scaled = s.asDiagonal() * H * s.asDiagonal();
  const Eigen::SelfAdjointEigenSolver<geometry::Matrix6d> eig(scaled, Eigen::EigenvaluesOnly);
  const double largest = eig.eigenvalues()(5);
  if (!(largest > 0.0)) return 0.0;
  return std::max(0.0, eig.eigenvalues()(0)) / largest;
}

bool gaussNewtonStep(const NormalEquations& ne, geometry::Vector6d& delta) {
  const Eigen::LDLT<geometry::Matrix6d> ldlt(ne.H);
  if (ldlt.info() != Eigen::Success) return false;
  delta = -ldlt.solve(ne.g);
  return delta.allFinite();
}

Iteration iterate(const NormalEquations& ne, std::size_t points, const IterationGate& gate,
                  const std::string& overlap_text, geometry::Pose3& T, RegistrationResult& result, bool& first) {
  if (ne.matched < gate.needed) {
    result.status = RegistrationStatus::TooFewCorrespondences;
    result.message = "only " + std::to_string(ne.matched) + " of " + std::to_string(points) + " source points " +
                     overlap_text + " (at least " + std::to_string(gate.needed) +
                     " needed): the clouds do not overlap at this guess";
    return Iteration::Failed;
  }
  if (first) {
    result.initial_cost = ne.cost / static_cast<double>(ne.count);
    first = false;
  }
  if (conditionRatio(ne.H, gate.radius) < gate.degeneracy_ratio) {
    result.status = RegistrationStatus::Degenerate;
    result.message = "the matched geometry does not constrain all six degrees of freedom (e.g. a single plane)";
    return Iteration::Failed;
  }
  geometry::Vector6d delta;
  if (!gaussNewtonStep(ne, delta)) {
    result.status = RegistrationStatus::NumericalFailure;
    result.message = "singular normal equations or a non-finite update";
    return Iteration::Failed;
  }
  T = T * geometry::se3Exp(delta);
  ++result.iterations;
  const bool small = delta.head<3>().norm() < gate.translation_tolerance && delta.tail<3>().norm() < gate.rotation_tolerance;
  return small ? Iteration::Converged : Iteration::Continue;
}

std::vector<Eigen::Vector3d> evenSubset(const std::vector<Eigen::Vector3d>& points, std::size_t count) {
  if (count == 0 || points.size() <= count) return points;
  const std::size_t stride = points.size() / count;
  std::vector<Eigen::Vector3d> out;
  out.reserve(points.size() / stride + 1);
  for (std::size_t i = 0; i < points.size(); i += stride) out.push_back(points[i]);
  return out;
}

std::size_t neededMatches(std::size_t source_points, std::size_t min_points, double min_ratio) {
  return std::max(min_points, static_cast<std::size_t>(std::ceil(min_ratio * static_cast<double>(source_points))));
}

}  // namespace mapstation::registration::detail
