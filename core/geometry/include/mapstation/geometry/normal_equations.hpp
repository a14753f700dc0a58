#pragma once
// The normal equations of a robust least-squares problem over one 6-dof pose, shared by the
// solvers (registration's ICP and NDT, the odometry's scan-to-map ICP, refinement's per-scan
// blocks): H delta = -g with H = sum J^T w J and g = sum J^T w r (iteratively reweighted least
// squares, w the kernel weight at the current residual), plus the sums the solvers report.
//
// sumInFixedBlocks adds them over fixed blocks of terms, in block order, whether the blocks are
// filled serially or on threads: floating-point addition is not associative, and a reduction whose
// split depended on work stealing would make threaded poses differ from serial ones (and from run
// to run) in the last bits, which the iterations then amplify.
#include <Eigen/Core>
#include <algorithm>
#include <cstddef>
#include <vector>

#include "mapstation/geometry/se3.hpp"

namespace mapstation::geometry {

struct PoseNormalEquations {
  Matrix6d H = Matrix6d::Zero();
  Vector6d g = Vector6d::Zero();
  double cost = 0.0;                 // sum of the robust costs, in the solver's convention
  std::size_t count = 0;             // residual blocks added
  double weighted_squares = 0.0;     // sum w |r|^2
  double weighted_dimensions = 0.0;  // sum w dim(r); with the above, the residual variance
  double squares = 0.0;              // sum |r|^2, unweighted (for an rmse)
  std::size_t dimensions = 0;        // sum dim(r)
  std::size_t matched = 0;           // points with at least one residual block (NDT: several)

  // One residual block r = f(x) of N rows with Jacobian J (N x 6), squared norm s = |r|^2, IRLS
  // weight w and robust cost rho: H += w J^T J, g += w J^T r. Scalar residuals whose callers sum in
  // another order (w r^2 as (w r) r) add their terms themselves, to keep their numbers.
  template <int N>
  void add(const Eigen::Matrix<double, N, 6>& J, const Eigen::Matrix<double, N, 1>& r, double s, double w, double rho) {
    H.noalias() += w * J.transpose() * J;
    g.noalias() += w * J.transpose() * r;
    cost += rho;
    weighted_squares += w * s;
    weighted_dimensions += static_cast<double>(N) * w;
    squares += s;
    dimensions += N;
    ++count;
  }

  PoseNormalEquations& operator+=(const PoseNormalEquations& o) {
    H += o.H;
    g += o.g;
    cost += o.cost;
    count += o.count;
    weighted_squares += o.weighted_squares;
    weighted_dimensions += o.weighted_dimensions;
    squares += o.squares;
    dimensions += o.dimensions;
    matched += o.matched;
    return *this;
  }
};

// Fills a value-initialized T for each block [b * block, min(n, (b + 1) * block)) of [0, n) with
// fill(begin, end, T&), then adds the blocks with += in block order. `run(blocks, job)` must call
// job(b) once for every b in [0, blocks), serially or on any threads: the sum is the same to the
// bit, because the blocks and the order of their sum never depend on who filled them.
template <typename T, typename Run, typename Fill>
T sumInFixedBlocks(std::size_t n, std::size_t block, const Run& run, const Fill& fill) {
  const std::size_t blocks = (n + block - 1) / block;
  std::vector<T> partial(blocks);
  run(blocks, [&](std::size_t b) { fill(b * block, std::min(n, (b + 1) * block), partial[b]); });
  T total{};
  for (const T& p : partial) total += p;
  return total;
}

}  // namespace mapstation::geometry
