#include "mapstation/registration/local_geometry.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cstdint>

#include "parallel.hpp"

namespace mapstation::registration {

LocalGeometry estimateLocalGeometry(const KdTree& tree, int k, bool want_covariances, int threads) {
  const auto& points = tree.points();
  LocalGeometry out;
  out.normals.assign(points.size(), Eigen::Vector3d::Zero());
  if (want_covariances) out.covariances.assign(points.size(), Eigen::Matrix3d::Zero());
  const std::size_t kk = static_cast<std::size_t>(std::max(3, k));
  detail::Parallel parallel(threads);
  parallel.forRange(points.size(), 256, [&](std::size_t b, std::size_t e) {
    std::vector<std::uint32_t> idx(kk);
    std::vector<double> d2(kk);
    for (std::size_t i = b; i < e; ++i) {
      const std::size_t found = tree.knn(points[i], kk, idx.data(), d2.data());
      if (found < 3) continue;
      Eigen::Vector3d mean = Eigen::Vector3d::Zero();
      for (std::size_t j = 0; j < found; ++j) mean += points[idx[j]];
      mean /= static_cast<double>(found);
      Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
      for (std::size_t j = 0; j < found; ++j) {
        const Eigen::Vector3d d = points[idx[j]] - mean;
        cov.noalias() += d * d.transpose();
      }
      cov /= static_cast<double>(found);
      if (want_covariances) out.covariances[i] = cov;
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov, Eigen::ComputeEigenvectors);
      // A surface: the smallest spread clearly below the middle one. Points on a line (one scan
      // ring seen edge-on) or in a blob have no reliable normal.
      const Eigen::Vector3d ev = eig.eigenvalues();
      if (ev(1) > 0.0 && ev(0) < 0.5 * ev(1)) out.normals[i] = eig.eigenvectors().col(0).normalized();
    }
  });
  return out;
}

void cloudMoments(const std::vector<Eigen::Vector3d>& points, Eigen::Vector3d& mean, Eigen::Matrix3d& covariance) {
  mean.setZero();
  covariance.setZero();
  if (points.empty()) return;
  for (const auto& p : points) mean += p;
  mean /= static_cast<double>(points.size());
  for (const auto& p : points) {
    const Eigen::Vector3d d = p - mean;
    covariance.noalias() += d * d.transpose();
  }
  covariance /= static_cast<double>(points.size());
}

Eigen::Vector3d principalExtents(const std::vector<Eigen::Vector3d>& points) {
  Eigen::Vector3d mean;
  Eigen::Matrix3d cov;
  cloudMoments(points, mean, cov);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov, Eigen::EigenvaluesOnly);
  return eig.eigenvalues().cwiseMax(0.0).cwiseSqrt();
}

}  // namespace mapstation::registration
