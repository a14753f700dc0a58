#include "mapstation/odometry/continuous_scan_alignment.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "mapstation/odometry/icp_residuals.hpp"
#include "mapstation/odometry/scan_preprocessing.hpp"

namespace mapstation::odometry {

using geometry::Pose3;
using geometry::Vector6d;
using Matrix12d = Eigen::Matrix<double, 12, 12>;
using Vector12d = Eigen::Matrix<double, 12, 1>;

std::string ContinuousAlignmentOptions::validate() const {
  if (!(max_correspondence_distance > 0.0)) return "max_correspondence_distance must be positive";
  if (!(kernel_scale > 0.0)) return "kernel_scale must be positive";
  if (max_iterations < 1) return "max_iterations must be >= 1";
  if (!(convergence > 0.0)) return "convergence must be positive";
  if (plane_neighbours < 3 || plane_neighbours > VoxelHashMap::kMaxNeighbours) return "plane_neighbours out of range";
  if (!(planarity_ratio > 0.0 && planarity_ratio < 1.0)) return "planarity_ratio must be in (0, 1)";
  return {};
}

ContinuousAlignmentResult alignScanContinuous(const std::vector<Eigen::Vector3d>& points,
                                              const std::vector<double>& times, const VoxelHashMap& map,
                                              const Pose3& pose_guess, const Vector6d& velocity_guess,
                                              const ContinuousAlignmentOptions& o) {
  if (times.size() != points.size()) throw std::invalid_argument("alignScanContinuous: one time per point needed");
  if (const std::string why = o.validate(); !why.empty()) throw std::invalid_argument("alignScanContinuous: " + why);
  ContinuousAlignmentResult result;
  result.pose = pose_guess;
  result.velocity = velocity_guess;
  double t_first = 0.0, t_end = 0.0;
  if (!finiteTimeSpan(times, t_first, t_end)) {
    result.message = "no finite point time";
    return result;
  }
  const int k = o.plane_neighbours;
  const double gate2 = o.max_correspondence_distance * o.max_correspondence_distance;
  const double support = std::max(o.max_correspondence_distance, map.voxelSize());
  Pose3 T = pose_guess;
  Vector6d v = velocity_guess;
  double scale = std::max(o.kernel_scale, o.max_correspondence_distance / 3.0);
  Eigen::Vector3d neighbours[VoxelHashMap::kMaxNeighbours];
  double squared[VoxelHashMap::kMaxNeighbours];
  for (int it = 0; it < o.max_iterations; ++it) {
    ++result.iterations;
    // The sweep is undistorted with the current velocity (ScanDeskewer's table), then associated.
    const ScanDeskewer deskew(times, v);
    Matrix12d H = Matrix12d::Zero();
    Vector12d g = Vector12d::Zero();
    std::size_t matched = 0;
    double squares = 0.0;
    for (std::size_t i = 0; i < points.size(); ++i) {
      if (!points[i].allFinite() || !std::isfinite(times[i])) continue;
      const Eigen::Vector3d p = deskew(points[i], i);
      const Eigen::Vector3d q = T * p;
      const int found = map.nearestNeighbours(q, k, support, neighbours, squared);
      if (found < 3 || squared[0] > gate2) continue;
      const auto plane = fitLocalPlane(neighbours, found, o.planarity_ratio);
      if (!plane) continue;
      RowJacobian J_end;
      const double r = pointToPlaneResidual(T, p, *plane, &J_end);
      // d/dv exp(tau v) p = tau [I, -[p]x] to first order, so dr/dv = tau * dr/dxi_end.
      const double tau = times[i] - t_end;
      Eigen::Matrix<double, 1, 12> J;
      J << J_end, tau * J_end;
      const double w = geometry::robustWeight(geometry::RobustKernelType::GemanMcClure, scale, r * r);
      H.noalias() += w * J.transpose() * J;
      g.noalias() += (w * r) * J.transpose();
      squares += r * r;
      ++matched;
    }
    result.correspondences = matched;
    result.rmse = matched ? std::sqrt(squares / matched) : 0.0;
    if (matched < o.min_correspondences) {
      result.message = "only " + std::to_string(matched) + " correspondences";
      return result;
    }
    // A little damping keeps the velocity well-posed where the sweep constrains it weakly.
    H.diagonal().array() += 1e-6 * H.diagonal().maxCoeff();
    const Eigen::LDLT<Matrix12d> ldlt(H);
    const Vector12d delta = -ldlt.solve(g);
    if (ldlt.info() != Eigen::Success || !delta.allFinite()) {
      result.message = "singular normal equations";
      return result;
    }
    T = T * geometry::se3Exp(delta.head<6>());
    v += delta.tail<6>();
    // A coarse scale only has to bring the estimate into the next one's basin.
    if (delta.norm() < 1e-3 && scale > o.kernel_scale) {
      scale = std::max(o.kernel_scale, scale / 3.0);
    } else if (delta.norm() < o.convergence && scale <= o.kernel_scale) {
      result.converged = true;
      break;
    }
  }
  result.ok = true;
  result.pose = geometry::orthonormalized(T);
  result.velocity = v;
  result.message = result.converged ? "converged" : "stopped at the iteration limit";
  return result;
}

}  // namespace mapstation::odometry
