#pragma once
// Aligning an estimated trajectory onto the reference before absolute errors are measured:
// Umeyama's closed-form least squares fit of the positions, rigid (SE(3)) or with scale (Sim(3)).
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "mapstation/geometry/trajectory.hpp"

namespace mapstation::evaluation {

enum class AlignmentMode {
  None,  // compare in the frames as given (e.g. both start at the identity)
  SE3,   // rotation + translation (evo -a)
  Sim3,  // rotation + translation + scale (evo -as), for monocular estimates
};
const char* alignmentModeName(AlignmentMode mode);                    // "none", "se3", "sim3"
std::optional<AlignmentMode> alignmentModeFromName(const std::string& name);

// Maps an estimated pose into the reference frame: p' = scale * R * p + t and R_i' = R * R_i.
struct Alignment {
  AlignmentMode mode = AlignmentMode::None;
  geometry::Pose3 transform = geometry::Pose3::Identity();  // R and t
  double scale = 1.0;
  // The positions span less than a plane (a straight line, or one point), so the rotation about
  // that line is not determined; the fit still minimizes the position error.
  bool degenerate = false;
  std::size_t pairs_used = 0;

  geometry::Pose3 apply(const geometry::Pose3& pose) const;
  geometry::Trajectory apply(const geometry::Trajectory& trajectory) const;
};

// Umeyama (1991), "Least-squares estimation of transformation parameters between two point
// patterns": the (s,) R, t minimizing sum |target_i - (s R source_i + t)|^2. Needs equal, non-zero
// sizes; with scale the source points must not all coincide. Throws EvaluationError otherwise.
Alignment umeyamaAlignment(const std::vector<Eigen::Vector3d>& source,
                           const std::vector<Eigen::Vector3d>& target, bool with_scale);

// Fits the estimate's positions onto the reference's (already associated, equal sizes).
// AlignmentMode::None returns the identity.
Alignment alignTrajectory(const geometry::Trajectory& reference,
                          const geometry::Trajectory& estimate, AlignmentMode mode);

}  // namespace mapstation::evaluation
