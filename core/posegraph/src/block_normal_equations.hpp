#pragma once
// The Gauss-Newton normal equations H dx = -g of a pose graph, kept in block form: one D x D
// block (D = 6 for SE(3), 3 for SE(2)) per free vertex and per pair of free vertices joined by a
// factor. The sparsity pattern, the map from each factor's blocks to the scalar entries of the
// upper triangle, and the symbolic Cholesky factorization (fill-reducing ordering) are computed
// once; every iteration only rewrites values. Factors write their own blocks (in parallel, no
// sharing), then each block column gathers its contributions (in parallel, deterministic order).
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <memory>
#include <utility>
#include <vector>

#include "mapstation/posegraph/options.hpp"

namespace mapstation::posegraph::detail {

class SparseCholesky;  // CHOLMOD or Eigen, behind one interface (block_normal_equations.cpp)

class BlockNormalEquations {
 public:
  // ends[f] = (free index of the factor's first vertex, of its second), -1 where the vertex is
  // fixed or absent (priors have no first vertex).
  BlockNormalEquations(int block_size, int free_blocks, const std::vector<std::pair<int, int>>& ends,
                       LinearSolverType solver, FillOrdering ordering = FillOrdering::BlockAmd);
  ~BlockNormalEquations();

  int blockSize() const { return D_; }
  // Factor f's storage: Hii, Hjj, Hij (D x D, column-major; Hij has the rows of i, columns of j),
  // then gi, gj. Written by linearization; ends that are -1 are ignored.
  double* factorBlocks(std::size_t f) { return factor_blocks_.data() + f * stride_; }
  std::size_t factorStride() const { return stride_; }

  // Gathers the factor blocks into H (upper triangle) and g.
  void assemble();
  const Eigen::VectorXd& gradient() const { return g_; }
  const Eigen::VectorXd& diagonal() const { return diag_; }
  // Solves (H + lambda * clamp(diag H)) dx = -g; false when the factorization fails.
  bool solve(double lambda, double min_diagonal, double max_diagonal, Eigen::VectorXd& dx);
  LinearSolverType solverUsed() const { return solver_type_; }
  // CHOLMOD's flops per factor nonzero (0 when CHOLMOD did not analyze): dense factors favour
  // its supernodal factorization, sparse ones Eigen's simplicial one (LinearSolverType::Auto).
  double flopsPerNonzero() const { return flops_per_nonzero_; }
  static constexpr double kSupernodalFlopsPerNonzero = 150.0;
  std::size_t nonZeros() const { return H_.nonZeros(); }

 private:
  struct Contribution {
    int factor;
    int slot;  // 0 Hii, 1 Hjj, 2 Hij as it is, 3 Hij transposed
  };
  int D_, n_;
  std::size_t stride_;
  std::vector<double> factor_blocks_;
  // Per block column c: the diagonal contributions, then each off-diagonal block (row < c).
  std::vector<int> diag_begin_;             // n + 1, into diag_contrib_
  std::vector<Contribution> diag_contrib_;
  std::vector<int> offdiag_begin_;          // n + 1, into offdiag_row_ / offdiag_contrib_begin_
  std::vector<int> offdiag_row_;
  std::vector<int> offdiag_contrib_begin_;  // +1 sentinel, into offdiag_contrib_
  std::vector<Contribution> offdiag_contrib_;

  Eigen::SparseMatrix<double> H_;  // upper triangle, values damped in solve()
  std::vector<double> undamped_;
  Eigen::VectorXd g_, diag_;
  LinearSolverType solver_type_;
  double flops_per_nonzero_ = 0.0;
  std::unique_ptr<SparseCholesky> cholesky_;
};

}  // namespace mapstation::posegraph::detail
