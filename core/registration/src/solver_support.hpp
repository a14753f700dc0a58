#pragma once
// Private helper shared by ICP and NDT: the normal equations (geometry's) of one linearization, the
// input checks that turn degenerate clouds into a clear status, and the Gauss-Newton step.
#include <Eigen/Core>
#include <algorithm>
#include <chrono>
#include <string>
#include <vector>

#include "mapstation/geometry/normal_equations.hpp"
#include "mapstation/geometry/se3.hpp"
#include "mapstation/registration/registration_result.hpp"

namespace mapstation::registration::detail {

// H delta = -g of the robust least squares problem (IRLS), summed by Parallel::reduce over fixed
// chunks; `count` is the residual blocks, `matched` the source points with at least one.
using NormalEquations = geometry::PoseNormalEquations;

// The work of each reduction chunk (fixed, so results do not depend on the thread count).
constexpr std::size_t kChunk = 512;

// The clock of one alignment, started when it is made; finish() stamps result.registration_ms.
struct AlignmentClock {
  std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();
  RegistrationResult& finish(RegistrationResult& result) const {
    result.registration_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    return result;
  }
};

// How every alignment starts: `result` names `method` and holds the initial guess; when the
// options' validate() found a problem, its status is InvalidOptions with that message, and false.
bool startAlignment(const std::string& method, const geometry::Pose3& initial_guess, const std::string& options_problem,
                    RegistrationResult& result);

// Empty, too small or single-plane clouds: sets status and message of `result` and returns false.
bool checkInputs(const std::vector<Eigen::Vector3d>& source, const std::vector<Eigen::Vector3d>& target,
                 std::size_t min_points, double min_thickness_ratio, RegistrationResult& result);

// RMS distance of the points from their centroid: the lever arm that converts radians to metres.
double cloudRadius(const std::vector<Eigen::Vector3d>& points);

// Smallest / largest eigenvalue of H with the rotation block scaled by `radius` (metres per
// radian), so translation and rotation compare in the same unit.
double conditionRatio(const geometry::Matrix6d& H, double radius);

// delta = -H^-1 g; false when the system is singular or the result is not finite.
bool gaussNewtonStep(const NormalEquations& ne, geometry::Vector6d& delta);

// The correspondence count a step needs: min_points and min_ratio of the source.
std::size_t neededMatches(std::size_t source_points, std::size_t min_points, double min_ratio);

// What one Gauss-Newton iteration did.
enum class Iteration { Continue, Converged, Failed };
struct IterationGate {
  std::size_t needed = 0;          // matched source points a step needs
  double radius = 1.0;             // see conditionRatio
  double degeneracy_ratio = 0.0;
  double translation_tolerance = 0.0, rotation_tolerance = 0.0;
};

// The gate of one coarse-to-fine stage of ICP or NDT (`options` has their common fields): the
// final stage needs `needed` matches and the full tolerances; a coarse one, on its subset of
// `stage_points`, needs its share and allows tolerances widened by coarse_tolerance_factor.
template <typename Options>
IterationGate stageGate(bool final_stage, std::size_t stage_points, std::size_t needed, const Options& options,
                        double radius) {
  const std::size_t stage_needed =
      final_stage ? needed
                  : neededMatches(stage_points, std::min(options.min_points, stage_points), options.min_correspondence_ratio);
  const double factor = final_stage ? 1.0 : options.coarse_tolerance_factor;
  return {stage_needed, radius, options.degeneracy_ratio, factor * options.translation_tolerance,
          factor * options.rotation_tolerance};
}

// One iteration on the linearization `ne` of `points` source points: checks that enough points
// matched and that H is well conditioned, then T <- T exp(delta) (right perturbation) and counts
// it in result.iterations. On failure it sets result's status and message (the caller then returns
// the initial guess, after prefixing the message with its stage); `overlap_text` ends the
// too-few-matches message ("have a target point within that distance"). The first call (`first` true) records result.initial_cost.
Iteration iterate(const NormalEquations& ne, std::size_t points, const IterationGate& gate,
                  const std::string& overlap_text, geometry::Pose3& T, RegistrationResult& result, bool& first);

// An even subset of about `count` points (all of them when count is 0 or not smaller).
std::vector<Eigen::Vector3d> evenSubset(const std::vector<Eigen::Vector3d>& points, std::size_t count);

}  // namespace mapstation::registration::detail
