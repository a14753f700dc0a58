#include "mapstation/posegraph/information.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

namespace mapstation::posegraph {
namespace {

// The floor for eigenvalues: relative to the largest magnitude, never exactly zero.
double eigenFloor(double largest_magnitude, double min_ratio) {
  return std::max(largest_magnitude * min_ratio, 1e-12);
}

}  // namespace

template <int N>
bool isPositiveDefinite(const Eigen::Matrix<double, N, N>& information, double min_ratio) {
  if (!information.allFinite()) return false;
  const Eigen::Matrix<double, N, N> S = 0.5 * (information + information.transpose());
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, N, N>> eig(S, Eigen::EigenvaluesOnly);
  const auto& l = eig.eigenvalues();
  const double largest = l.cwiseAbs().maxCoeff();
  return l.minCoeff() > 0.0 && l.minCoeff() >= eigenFloor(largest, min_ratio);
}

template <int N>
Eigen::Matrix<double, N, N> nearestPositiveDefinite(const Eigen::Matrix<double, N, N>& information, double min_ratio) {
  const Eigen::Matrix<double, N, N> S = 0.5 * (information + information.transpose());
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, N, N>> eig(S);
  Eigen::Matrix<double, N, 1> l = eig.eigenvalues();
  const double floor = eigenFloor(l.cwiseAbs().maxCoeff(), min_ratio);
  l = l.cwiseMax(floor);
  return eig.eigenvectors() * l.asDiagonal() * eig.eigenvectors().transpose();
}

template bool isPositiveDefinite<3>(const Eigen::Matrix3d&, double);
template bool isPositiveDefinite<6>(const Eigen::Matrix<double, 6, 6>&, double);
template Eigen::Matrix3d nearestPositiveDefinite<3>(const Eigen::Matrix3d&, double);
template Eigen::Matrix<double, 6, 6> nearestPositiveDefinite<6>(const Eigen::Matrix<double, 6, 6>&, double);

}  // namespace mapstation::posegraph
