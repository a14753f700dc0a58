#include "mapstation/odometry/icp_residuals.hpp"

#include <Eigen/Eigenvalues>

namespace mapstation::odometry {

Neighbourhood classifyNeighbourhood(const Eigen::Vector3d* points, int count, double planarity_ratio) {
  Neighbourhood result;
  if (count < 3) return result;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (int i = 0; i < count; ++i) mean += points[i];
  mean /= count;
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (int i = 0; i < count; ++i) {
    const Eigen::Vector3d d = points[i] - mean;
    covariance.noalias() += d * d.transpose();
  }
  covariance /= count;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen;
  eigen.computeDirect(covariance);  // closed form; eigenvalues ascending
  const Eigen::Vector3d& lambda = eigen.eigenvalues();
  result.plane.centroid = mean;
  result.plane.normal = eigen.eigenvectors().col(0).normalized();
  if (!(lambda(1) > planarity_ratio * lambda(2))) {
    result.shape = NeighbourhoodShape::Line;
  } else if (lambda(0) < planarity_ratio * lambda(1)) {
    result.shape = NeighbourhoodShape::Plane;
  }
  return result;
}

std::optional<LocalPlane> fitLocalPlane(const Eigen::Vector3d* points, int count, double planarity_ratio) {
  const Neighbourhood n = classifyNeighbourhood(points, count, planarity_ratio);
  if (count < 3 || n.shape != NeighbourhoodShape::Plane) return std::nullopt;
  return n.plane;
}

double pointToPlaneResidual(const geometry::Pose3& T, const Eigen::Vector3d& p, const LocalPlane& plane,
                            RowJacobian* jacobian) {
  const Eigen::Vector3d q = T * p;
  if (jacobian) {
    const Eigen::Vector3d n_body = T.linear().transpose() * plane.normal;  // R^T n
    jacobian->head<3>() = n_body.transpose();
    jacobian->tail<3>() = p.cross(n_body).transpose();
  }
  return plane.normal.dot(q - plane.centroid);
}

Eigen::Vector3d pointToPointResidual(const geometry::Pose3& T, const Eigen::Vector3d& p, const Eigen::Vector3d& q,
                                     PointJacobian* jacobian) {
  if (jacobian) {
    const Eigen::Matrix3d& R = T.linear();
    jacobian->leftCols<3>() = R;
    jacobian->rightCols<3>() = -R * geometry::hat(p);
  }
  return T * p - q;
}

}  // namespace mapstation::odometry
