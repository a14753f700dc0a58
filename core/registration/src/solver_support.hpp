#pragma once
// Private helper shared by ICP and NDT: the summed normal equations of one linearization, the
// input checks that turn degenerate clouds into a clear status, and the Gauss-Newton step.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "mapstation/geometry/se3.hpp"
#include "mapstation/registration/registration_result.hpp"

namespace mapstation::registration::detail {

// H delta = -g of the robust least squares problem (IRLS: H = sum J^T w J, g = sum J^T w r).
struct NormalEquations {
  geometry::Matrix6d H = geometry::Matrix6d::Zero();
  geometry::Vector6d g = geometry::Vector6d::Zero();
  double cost = 0.0;                 // sum rho(|r|^2)
  double weighted_squares = 0.0;     // sum w |r|^2
  double weighted_dimensions = 0.0;  // sum w * dim(r)
  std::size_t matched = 0;           // source points with at least one residual
  std::size_t residuals = 0;

  NormalEquations& operator+=(const NormalEquations& o) {
    H += o.H;
    g += o.g;
    cost += o.cost;
    weighted_squares += o.weighted_squares;
    weighted_dimensions += o.weighted_dimensions;
    matched += o.matched;
    residuals += o.residuals;
    return *this;
  }
};

// The work of each reduction chunk (fixed, so results do not depend on the thread count).
constexpr std::size_t kChunk = 512;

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

// What one Gauss-Newton iteration did.
enum class Iteration { Continue, Converged, Failed };
struct IterationGate {
  std::size_t needed = 0;          // matched source points a step needs
  double radius = 1.0;             // see conditionRatio
  double degeneracy_ratio = 0.0;
  double translation_tolerance = 0.0, rotation_tolerance = 0.0;
};

// One iteration on the linearization `ne` of `points` source points: checks that enough points
// matched and that H is well conditioned, then T <- T exp(delta) (right perturbation) and counts
// it in result.iterations. On failure it sets result's status and message (the caller then returns
// the initial guess, after prefixing the message with its stage); `overlap_text` ends the
// too-few-matches message ("have a target point within that distance"). The first call (`first` true) records result.initial_cost.
Iteration iterate(const NormalEquations& ne, std::size_t points, const IterationGate& gate,
                  const std::string& overlap_text, geometry::Pose3& T, RegistrationResult& result, bool& first);

// An even subset of about `count` points (all of them when count is 0 or not smaller).
std::vector<Eigen::Vector3d> evenSubset(const std::vector<Eigen::Vector3d>& points, std::size_t count);

// The correspondence count a step needs: min_points and min_ratio of the source.
std::size_t neededMatches(std::size_t source_points, std::size_t min_points, double min_ratio);

}  // namespace mapstation::registration::detail
