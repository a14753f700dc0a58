#pragma once
// Local surface shape from the k nearest neighbours of each point: the covariance of the
// neighbourhood and, from its smallest eigenvector, the surface normal. Point-to-plane ICP needs
// target normals; the planarity check of degenerate input uses the whole-cloud covariance.
#include <Eigen/Core>
#include <vector>

#include "mapstation/registration/kdtree.hpp"

namespace mapstation::registration {

struct LocalGeometry {
  // Unit normals (sign arbitrary); a zero vector where fewer than 3 neighbours were found or the
  // neighbourhood is not a surface (no clear smallest eigenvalue).
  std::vector<Eigen::Vector3d> normals;
  // The neighbourhood covariance of each point (metres squared).
  std::vector<Eigen::Matrix3d> covariances;
};

// For every point of `tree`, from its k nearest neighbours (the point itself included).
// `want_covariances` false skips storing them. Same output for any `threads`.
LocalGeometry estimateLocalGeometry(const KdTree& tree, int k, bool want_covariances, int threads = 1);

// Mean and covariance of a whole cloud (zero for an empty one).
void cloudMoments(const std::vector<Eigen::Vector3d>& points, Eigen::Vector3d& mean, Eigen::Matrix3d& covariance);

// Eigenvalues of the whole-cloud covariance, ascending, as standard deviations (metres): the
// extent of the cloud along its three principal axes.
Eigen::Vector3d principalExtents(const std::vector<Eigen::Vector3d>& points);

}  // namespace mapstation::registration
