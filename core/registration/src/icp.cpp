#include "mapstation/registration/icp.hpp"

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>

#include "mapstation/registration/local_geometry.hpp"
#include "mapstation/registration/residuals.hpp"
#include "parallel.hpp"
#include "solver_support.hpp"

namespace mapstation::registration {
namespace {

using detail::NormalEquations;
using geometry::Matrix6d;
using geometry::Pose3;
using geometry::Vector6d;

// One linearization at T: every source point is matched to its nearest target point within
// max_distance and contributes its residual (eq. 7 or the plane distance) with the kernel weight.
NormalEquations linearize(const std::vector<Eigen::Vector3d>& source, const IcpTarget& target, const Pose3& T,
                          double max_distance, const RobustKernel& kernel, bool plane, detail::Parallel& parallel) {
  const double max2 = max_distance * max_distance;
  const Eigen::Matrix3d R = T.linear();
  const auto& tpoints = target.points();
  const auto& normals = target.normals();
  return parallel.reduce<NormalEquations>(
      source.size(), detail::kChunk, [&](std::size_t b, std::size_t e, NormalEquations& ne) {
        for (std::size_t i = b; i < e; ++i) {
          const Eigen::Vector3d& p = source[i];
          const Eigen::Vector3d q = T * p;
          std::uint32_t j = 0;
          double d2 = 0.0;
          if (!target.tree().nearest(q, max2, j, d2)) continue;
          if (plane) {
            const Eigen::Vector3d& n = normals[j];
            if (n.squaredNorm() == 0.0) continue;  // no surface there
            const double r = n.dot(q - tpoints[j]);
            // J = [m^T, (p x m)^T] with m = R^T n (the normal in the source frame).
            const Eigen::Vector3d m = R.transpose() * n;
            Vector6d J;
            J << m, p.cross(m);
            const double s = r * r;
            const double w = kernel.weight(s);
            ne.H.noalias() += w * J * J.transpose();
            ne.g.noalias() += (w * r) * J;
            ne.cost += kernel.cost(s);
            ne.weighted_squares += w * s;
            ne.weighted_dimensions += w;
          } else {
            const Eigen::Vector3d r = q - tpoints[j];
            const Matrix36d J = transformedPointJacobian(T, p);
            const double s = r.squaredNorm();
            const double w = kernel.weight(s);
            ne.H.noalias() += w * J.transpose() * J;
            ne.g.noalias() += w * J.transpose() * r;
            ne.cost += kernel.cost(s);
            ne.weighted_squares += w * s;
            ne.weighted_dimensions += 3.0 * w;
          }
          ++ne.matched;
          ++ne.residuals;
        }
      });
}

RobustKernel stageKernel(const RobustKernel& kernel, double stage_distance, double final_distance) {
  RobustKernel k = kernel;
  k.scale = kernel.scale * std::max(1.0, stage_distance / final_distance);
  return k;
}

struct FitnessSums {
  std::size_t inliers = 0;
  double squares = 0.0;
  FitnessSums& operator+=(const FitnessSums& o) {
    inliers += o.inliers;
    squares += o.squares;
    return *this;
  }
};

}  // namespace

std::string IcpOptions::validate() const {
  if (correspondence_distances.empty()) return "icp.correspondence_distances must list at least one distance";
  for (double d : correspondence_distances) {
    if (!(d > 0.0) || !std::isfinite(d)) return "icp.correspondence_distances must be positive and finite";
  }
  if (max_iterations < 1) return "icp.max_iterations must be at least 1";
  if (!(kernel.scale > 0.0)) return "icp.kernel scale must be positive";
  if (!(translation_tolerance > 0.0) || !(rotation_tolerance > 0.0)) return "icp tolerances must be positive";
  if (!(coarse_tolerance_factor >= 1.0)) return "icp.coarse_tolerance_factor must be at least 1";
  if (min_points < 3) return "icp.min_points must be at least 3";
  if (!(min_correspondence_ratio >= 0.0 && min_correspondence_ratio <= 1.0)) {
    return "icp.min_correspondence_ratio must lie in [0, 1]";
  }
  if (!(min_thickness_ratio >= 0.0 && min_thickness_ratio < 1.0)) return "icp.min_thickness_ratio must lie in [0, 1)";
  if (!(degeneracy_ratio >= 0.0 && degeneracy_ratio < 1.0)) return "icp.degeneracy_ratio must lie in [0, 1)";
  if (threads < 0) return "icp.threads must be 0 (all cores) or positive";
  return {};
}

IcpTarget::IcpTarget(std::vector<Eigen::Vector3d> points, bool with_normals, int normal_neighbours, int threads)
    : tree_(std::move(points)) {
  if (with_normals) normals_ = estimateLocalGeometry(tree_, normal_neighbours, false, threads).normals;
}

void evaluateFitness(const std::vector<Eigen::Vector3d>& source, const KdTree& target, const Pose3& T,
                     double max_distance, int threads, RegistrationResult& result) {
  detail::Parallel parallel(threads);
  const double max2 = max_distance * max_distance;
  const FitnessSums sums =
      parallel.reduce<FitnessSums>(source.size(), detail::kChunk, [&](std::size_t b, std::size_t e, FitnessSums& s) {
        for (std::size_t i = b; i < e; ++i) {
          std::uint32_t j = 0;
          double d2 = 0.0;
          if (target.nearest(T * source[i], max2, j, d2)) {
            ++s.inliers;
            s.squares += d2;
          }
        }
      });
  result.inliers = sums.inliers;
  result.fitness = source.empty() ? 0.0 : static_cast<double>(sums.inliers) / static_cast<double>(source.size());
  result.inlier_rmse = sums.inliers ? std::sqrt(sums.squares / static_cast<double>(sums.inliers)) : 0.0;
}

RegistrationResult alignIcp(const std::vector<Eigen::Vector3d>& source, const IcpTarget& target,
                            const Pose3& initial_guess, const IcpOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  RegistrationResult result;
  const bool plane = options.variant == IcpVariant::PointToPlane;
  result.method = plane ? "plane-icp" : "icp";
  result.T_target_source = initial_guess;
  result.max_iterations = options.max_iterations;
  result.threads_given = options.threads;
  const auto finish = [&](RegistrationResult& r) -> RegistrationResult& {
    r.registration_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    return r;
  };
  if (std::string problem = options.validate(); !problem.empty()) {
    result.status = RegistrationStatus::InvalidOptions;
    result.message = problem;
    return finish(result);
  }
  if (plane && !target.hasNormals() && !target.points().empty()) {
    result.status = RegistrationStatus::InvalidOptions;
    result.message = "point-to-plane ICP needs a target built with normals";
    return finish(result);
  }
  if (!detail::checkInputs(source, target.points(), options.min_points, options.min_thickness_ratio, result)) {
    return finish(result);
  }
  detail::Parallel parallel(options.threads);
  result.threads_used = parallel.threads();
  const double radius = detail::cloudRadius(source);
  const double final_distance = options.correspondence_distances.back();
  const std::size_t needed = detail::neededMatches(source.size(), options.min_points, options.min_correspondence_ratio);

  const std::vector<Eigen::Vector3d> coarse = detail::evenSubset(source, options.coarse_points);

  Pose3 T = initial_guess;
  bool converged = false;
  bool first = true;
  for (std::size_t stage = 0; stage < options.correspondence_distances.size(); ++stage) {
    const double distance = options.correspondence_distances[stage];
    const RobustKernel kernel = stageKernel(options.kernel, distance, final_distance);
    const bool last_stage = stage + 1 == options.correspondence_distances.size();
    const std::vector<Eigen::Vector3d>& points = last_stage ? source : coarse;
    const std::size_t stage_needed =
        last_stage ? needed : detail::neededMatches(points.size(), std::min(options.min_points, points.size()),
                                                    options.min_correspondence_ratio);
    const double factor = last_stage ? 1.0 : options.coarse_tolerance_factor;
    converged = false;
    const detail::IterationGate gate{stage_needed, radius, options.degeneracy_ratio,
                                     factor * options.translation_tolerance, factor * options.rotation_tolerance};
    while (result.iterations < options.max_iterations) {
      const NormalEquations ne = linearize(points, target, T, distance, kernel, plane, parallel);
      const auto step = detail::iterate(ne, points.size(), gate,
                                        "have a target point within that distance", T, result, first);
      if (step == detail::Iteration::Failed) {
        char text[160];
        std::snprintf(text, sizeof text, "ICP stage %zu of %zu (%.2f m correspondence distance): ", stage + 1,
                      options.correspondence_distances.size(), distance);
        result.message = text + result.message;
        result.T_target_source = initial_guess;
        return finish(result);
      }
      if (step == detail::Iteration::Converged) {
        converged = true;
        break;
      }
    }
    if (!converged && !last_stage && result.iterations >= options.max_iterations) break;
  }
  T = geometry::orthonormalized(T);

  // Figures at the solution with the final gate and kernel.
  const NormalEquations ne = linearize(source, target, T, final_distance, options.kernel, plane, parallel);
  if (ne.matched < needed) {
    result.status = RegistrationStatus::TooFewCorrespondences;
    result.message = "ICP at the solution: only " + std::to_string(ne.matched) + " of " + std::to_string(source.size()) +
                     " source points have a target point within " + std::to_string(final_distance) + " m (at least " +
                     std::to_string(needed) + " needed)";
    result.T_target_source = initial_guess;
    return finish(result);
  }
  result.final_cost = ne.cost / static_cast<double>(ne.residuals);
  constexpr double kMinVariance = 1e-6;  // (1 mm)^2: LiDAR noise below this is not credible
  const double variance = ne.weighted_dimensions > 0.0 ? ne.weighted_squares / ne.weighted_dimensions : 0.0;
  result.information = ne.H / std::max(variance, kMinVariance);
  evaluateFitness(source, target.tree(), T, final_distance, options.threads, result);
  result.T_target_source = T;
  result.status = converged ? RegistrationStatus::Converged : RegistrationStatus::MaxIterations;
  result.message = converged ? "converged" : "stopped at the iteration limit (" + std::to_string(options.max_iterations) + ")";
  return finish(result);
}

}  // namespace mapstation::registration
