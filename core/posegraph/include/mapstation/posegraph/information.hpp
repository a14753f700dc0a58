#pragma once
// Information matrices from real graphs are not always positive definite (rounded, rank
// deficient, or with negative eigenvalues). Such an edge would make the normal equations
// indefinite, so it is projected onto the nearest (Frobenius) positive definite matrix: the
// symmetric part with eigenvalues clamped to min_ratio * the largest |eigenvalue| (and to a tiny
// absolute floor when every eigenvalue is <= 0).
#include <Eigen/Core>

namespace mapstation::posegraph {

// True when the symmetric part is positive definite with eigenvalues >= min_ratio * largest.
template <int N>
bool isPositiveDefinite(const Eigen::Matrix<double, N, N>& information, double min_ratio = 1e-9);

template <int N>
Eigen::Matrix<double, N, N> nearestPositiveDefinite(const Eigen::Matrix<double, N, N>& information,
                                                    double min_ratio = 1e-9);

}  // namespace mapstation::posegraph
