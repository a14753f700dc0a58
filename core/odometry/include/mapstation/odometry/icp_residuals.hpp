#pragma once
// The residual models of the scan-to-map ICP and their Jacobians, exposed so tests can check them
// against numeric differences. Poses are perturbed on the right, T * exp(delta) with delta =
// (rho, phi) as in geometry::se3Exp: the increment lives in the scan frame, which is also the
// frame in which the pose-graph edge T_i^-1 T_j is perturbed, so J^T W J is directly its
// information.
#include <Eigen/Core>
#include <optional>

#include "mapstation/geometry/robust_kernel.hpp"
#include "mapstation/geometry/se3.hpp"

namespace mapstation::odometry {

using RowJacobian = Eigen::Matrix<double, 1, 6>;
using PointJacobian = Eigen::Matrix<double, 3, 6>;

// A plane through `centroid` with unit `normal`, fitted to a few map points.
struct LocalPlane {
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
};

// The shape of a few neighbouring map points, from the eigenvalues l0 <= l1 <= l2 of their
// covariance: a plane is thin in one direction (l0 < ratio l1) and spread in two (l1 > ratio l2);
// a line is thin in two (l1 <= ratio l2); anything else is scatter (vegetation, clutter, corners).
enum class NeighbourhoodShape { Plane, Line, Scatter };

struct Neighbourhood {
  NeighbourhoodShape shape = NeighbourhoodShape::Scatter;
  LocalPlane plane;  // the best-fit plane (meaningful for Shape::Plane)
};

// count >= 3 points. The line test matters on sparse scan lines: the points of one LiDAR ring
// with range noise lie on the ring's cone, whose tangent plane fits them perfectly while the
// surface's real plane is far off; such a neighbourhood must not be taken for a plane.
Neighbourhood classifyNeighbourhood(const Eigen::Vector3d* points, int count, double planarity_ratio);

// The plane of a Shape::Plane neighbourhood, nullopt for any other shape or fewer than 3 points.
std::optional<LocalPlane> fitLocalPlane(const Eigen::Vector3d* points, int count, double planarity_ratio);

// Point-to-plane: r = n^T (T p - c). With q = T exp(delta) p ~ R (p + rho + phi x p) + t:
// dr/drho = (R^T n)^T and dr/dphi = -(R^T n)^T [p]x = (p x R^T n)^T.
double pointToPlaneResidual(const geometry::Pose3& T, const Eigen::Vector3d& p, const LocalPlane& plane,
                            RowJacobian* jacobian = nullptr);

// Point-to-point: r = T p - q, with dr/drho = R and dr/dphi = -R [p]x.
Eigen::Vector3d pointToPointResidual(const geometry::Pose3& T, const Eigen::Vector3d& p, const Eigen::Vector3d& q,
                                     PointJacobian* jacobian = nullptr);

// The odometry's robust kernel is Geman-McClure (geometry/robust_kernel.hpp): with c the scale,
// rho(r) = c^2 r^2 / (c^2 + r^2) and the IRLS weight c^4 / (c^2 + r^2)^2, 1 for small residuals,
// 1/4 at r = c, ~ (c/r)^4 beyond, so outliers fade out smoothly instead of being cut at the
// threshold. The odometry minimises (1/2) sum rho.

}  // namespace mapstation::odometry
