#include "block_normal_equations.hpp"

#include <tbb/parallel_for.h>

#include <cholmod.h>

#include <Eigen/OrderingMethods>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <map>
#include <stdexcept>

namespace mapstation::posegraph::detail {

class SparseCholesky {
 public:
  virtual ~SparseCholesky() = default;
  // `permutation`: the fill-reducing ordering of the scalar unknowns (from the block pattern);
  // empty to let the solver choose.
  virtual void analyze(const Eigen::SparseMatrix<double>& H, const std::vector<int>& permutation) = 0;
  virtual bool factorize(const Eigen::SparseMatrix<double>& H) = 0;
  virtual Eigen::VectorXd solve(const Eigen::VectorXd& b) = 0;
  // After analyze (CHOLMOD only): CHOLMOD's estimate of flops per factor nonzero, the measure
  // behind its supernodal / simplicial choice.
  virtual double flopsPerNonzero() const { return 0.0; }
};

namespace {

// Eigen's simplicial LDL' with its AMD ordering on the scalar matrix.
class EigenCholesky : public SparseCholesky {
 public:
  void analyze(const Eigen::SparseMatrix<double>& H, const std::vector<int>&) override { solver_.analyzePattern(H); }
  bool factorize(const Eigen::SparseMatrix<double>& H) override {
    solver_.factorize(H);
    return solver_.info() == Eigen::Success;
  }
  Eigen::VectorXd solve(const Eigen::VectorXd& b) override { return solver_.solve(b); }

 private:
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Upper, Eigen::AMDOrdering<int>> solver_;
};

// CHOLMOD called directly: the fill-reducing ordering is computed on the block pattern (n x n
// instead of nD x nD, as Ceres does) and given to cholmod_analyze_p; CHOLMOD picks supernodal or
// simplicial from the fill. The matrix is viewed in place (no copy per iteration).
class CholmodCholesky : public SparseCholesky {
 public:
  CholmodCholesky() {
    cholmod_start(&common_);
    common_.supernodal = CHOLMOD_AUTO;
    common_.print = 0;
  }
  ~CholmodCholesky() override {
    if (factor_) cholmod_free_factor(&factor_, &common_);
    cholmod_finish(&common_);
  }
  void analyze(const Eigen::SparseMatrix<double>& H, const std::vector<int>& permutation) override {
    cholmod_sparse A = view(H);
    std::vector<int> perm = permutation;
    if (!perm.empty()) {
      common_.nmethods = 1;
      common_.method[0].ordering = CHOLMOD_GIVEN;
      common_.postorder = 1;
    }
    factor_ = cholmod_analyze_p(&A, perm.empty() ? nullptr : perm.data(), nullptr, 0, &common_);
    if (!factor_) throw std::runtime_error("CHOLMOD could not analyze the normal equations");
  }
  double flopsPerNonzero() const override { return common_.lnz > 0 ? common_.fl / common_.lnz : 0.0; }
  bool factorize(const Eigen::SparseMatrix<double>& H) override {
    cholmod_sparse A = view(H);
    cholmod_factorize(&A, factor_, &common_);
    return common_.status == CHOLMOD_OK && factor_->minor == factor_->n;
  }
  Eigen::VectorXd solve(const Eigen::VectorXd& b) override {
    cholmod_dense B{};
    B.nrow = B.d = static_cast<std::size_t>(b.size());
    B.ncol = 1;
    B.nzmax = B.nrow;
    B.x = const_cast<double*>(b.data());
    B.xtype = CHOLMOD_REAL;
    B.dtype = CHOLMOD_DOUBLE;
    cholmod_dense* X = cholmod_solve(CHOLMOD_A, factor_, &B, &common_);
    Eigen::VectorXd x;
    if (X) {
      x = Eigen::Map<const Eigen::VectorXd>(static_cast<const double*>(X->x), b.size());
      cholmod_free_dense(&X, &common_);
    }
    return x;
  }

 private:
  static cholmod_sparse view(const Eigen::SparseMatrix<double>& H) {
    cholmod_sparse A{};
    A.nrow = A.ncol = static_cast<std::size_t>(H.rows());
    A.nzmax = static_cast<std::size_t>(H.nonZeros());
    A.p = const_cast<int*>(H.outerIndexPtr());
    A.i = const_cast<int*>(H.innerIndexPtr());
    A.x = const_cast<double*>(H.valuePtr());
    A.stype = 1;  // upper triangle stored
    A.itype = CHOLMOD_INT;
    A.xtype = CHOLMOD_REAL;
    A.dtype = CHOLMOD_DOUBLE;
    A.sorted = 1;
    A.packed = 1;
    return A;
  }
  cholmod_common common_{};
  cholmod_factor* factor_ = nullptr;
};

// METIS nested dissection of the (symmetric, full pattern) block graph, via CHOLMOD.
std::vector<int> nestedDissection(const Eigen::SparseMatrix<double>& blocks) {
  cholmod_common common{};
  cholmod_start(&common);
  cholmod_sparse A{};
  A.nrow = A.ncol = static_cast<std::size_t>(blocks.rows());
  A.nzmax = static_cast<std::size_t>(blocks.nonZeros());
  A.p = const_cast<int*>(blocks.outerIndexPtr());
  A.i = const_cast<int*>(blocks.innerIndexPtr());
  A.x = const_cast<double*>(blocks.valuePtr());
  A.stype = 1;  // symmetric: the upper triangle of the full pattern is read
  A.itype = CHOLMOD_INT;
  A.xtype = CHOLMOD_REAL;
  A.dtype = CHOLMOD_DOUBLE;
  A.sorted = 1;
  A.packed = 1;
  std::vector<int> perm(static_cast<std::size_t>(blocks.rows()));
  const int ok = cholmod_metis(&A, nullptr, 0, 1, perm.data(), &common);
  cholmod_finish(&common);
  if (!ok) throw std::runtime_error("METIS could not order the normal equations");
  return perm;
}

}  // namespace

BlockNormalEquations::BlockNormalEquations(int block_size, int free_blocks,
                                           const std::vector<std::pair<int, int>>& ends, LinearSolverType solver,
                                           FillOrdering ordering)
    : D_(block_size), n_(free_blocks), stride_(static_cast<std::size_t>(3 * block_size * block_size + 2 * block_size)),
      factor_blocks_(ends.size() * stride_, 0.0), solver_type_(solver) {
  const int D = D_;
  // Contributions per block, grouped by block column: the upper triangle is stored (CHOLMOD's
  // supernodal factorization works on it; a lower one would be transposed every iteration), so
  // block (row, col) has row < col. Hij has the rows of i and the columns of j.
  std::vector<std::vector<Contribution>> diag(n_);
  std::vector<std::map<int, std::vector<Contribution>>> offdiag(n_);
  for (std::size_t f = 0; f < ends.size(); ++f) {
    const auto [i, j] = ends[f];
    if (i >= 0) diag[i].push_back({static_cast<int>(f), 0});
    if (j >= 0) diag[j].push_back({static_cast<int>(f), 1});
    if (i >= 0 && j >= 0) {
      if (i == j) throw std::invalid_argument("a factor joins a vertex to itself");
      if (i < j) offdiag[j][i].push_back({static_cast<int>(f), 2});
      else offdiag[i][j].push_back({static_cast<int>(f), 3});
    }
  }
  diag_begin_.assign(n_ + 1, 0);
  offdiag_begin_.assign(n_ + 1, 0);
  for (int c = 0; c < n_; ++c) {
    diag_begin_[c + 1] = diag_begin_[c] + static_cast<int>(diag[c].size());
    diag_contrib_.insert(diag_contrib_.end(), diag[c].begin(), diag[c].end());
    offdiag_begin_[c + 1] = offdiag_begin_[c] + static_cast<int>(offdiag[c].size());
    for (const auto& [row, list] : offdiag[c]) {
      offdiag_row_.push_back(row);
      offdiag_contrib_begin_.push_back(static_cast<int>(offdiag_contrib_.size()));
      offdiag_contrib_.insert(offdiag_contrib_.end(), list.begin(), list.end());
    }
  }
  offdiag_contrib_begin_.push_back(static_cast<int>(offdiag_contrib_.size()));

  // Scalar column c*D+b holds D rows per off-diagonal block of block column c (increasing block
  // row), then the diagonal block's rows 0..b, so the diagonal entry ends the column: the layout
  // assemble() writes into.
  const int N = n_ * D;
  H_.resize(N, N);
  std::vector<int> outer(N + 1, 0);
  for (int c = 0; c < n_; ++c) {
    const int blocks = offdiag_begin_[c + 1] - offdiag_begin_[c];
    for (int b = 0; b < D; ++b) outer[c * D + b + 1] = outer[c * D + b] + D * blocks + (b + 1);
  }
  H_.resizeNonZeros(outer[N]);
  std::copy(outer.begin(), outer.end(), H_.outerIndexPtr());
  int* inner = H_.innerIndexPtr();
  for (int c = 0; c < n_; ++c) {
    for (int b = 0; b < D; ++b) {
      int k = outer[c * D + b];
      for (int o = offdiag_begin_[c]; o < offdiag_begin_[c + 1]; ++o) {
        for (int a = 0; a < D; ++a) inner[k++] = offdiag_row_[o] * D + a;
      }
      for (int a = 0; a <= b; ++a) inner[k++] = c * D + a;
    }
  }
  std::fill(H_.valuePtr(), H_.valuePtr() + outer[N], 0.0);
  undamped_.assign(outer[N], 0.0);
  g_.setZero(N);
  diag_.setZero(N);
  // Symbolic factorization once, on the pattern, with the ordering computed on the n x n block
  // graph (each block's D unknowns kept together).
  std::vector<int> permutation;
  if (solver != LinearSolverType::EigenLDLT && ordering != FillOrdering::CholmodDefault) {
    Eigen::SparseMatrix<double> blocks(n_, n_);
    std::vector<Eigen::Triplet<double>> entries;
    for (int c = 0; c < n_; ++c) {
      entries.emplace_back(c, c, 1.0);
      for (int o = offdiag_begin_[c]; o < offdiag_begin_[c + 1]; ++o) {
        entries.emplace_back(offdiag_row_[o], c, 1.0);
        entries.emplace_back(c, offdiag_row_[o], 1.0);
      }
    }
    blocks.setFromTriplets(entries.begin(), entries.end());
    std::vector<int> block_order(static_cast<std::size_t>(n_));
    if (ordering == FillOrdering::BlockAmd) {
      Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> amd;
      Eigen::AMDOrdering<int>()(blocks, amd);
      // Eigen's AMD returns, like CSparse, indices()[k] = the old block placed k-th (Eigen uses
      // it as P^-1), which is CHOLMOD's convention for a given ordering.
      for (int k = 0; k < n_; ++k) block_order[k] = amd.indices()[k];
    } else {
      block_order = nestedDissection(blocks);
    }
    permutation.resize(static_cast<std::size_t>(N));
    for (int k = 0; k < n_; ++k) {
      for (int a = 0; a < D; ++a) permutation[k * D + a] = block_order[k] * D + a;
    }
  }
  if (solver == LinearSolverType::EigenLDLT) {
    cholesky_ = std::make_unique<EigenCholesky>();
    cholesky_->analyze(H_, {});
    return;
  }
  cholesky_ = std::make_unique<CholmodCholesky>();
  cholesky_->analyze(H_, permutation);
  solver_type_ = LinearSolverType::Cholmod;
  flops_per_nonzero_ = cholesky_->flopsPerNonzero();
  if (solver == LinearSolverType::Auto && flops_per_nonzero_ < kSupernodalFlopsPerNonzero) {
    cholesky_ = std::make_unique<EigenCholesky>();
    cholesky_->analyze(H_, {});
    solver_type_ = LinearSolverType::EigenLDLT;
  }
}

BlockNormalEquations::~BlockNormalEquations() = default;

void BlockNormalEquations::assemble() {
  const int D = D_;
  const int DD = D * D;
  const int* outer = H_.outerIndexPtr();
  tbb::parallel_for(tbb::blocked_range<int>(0, n_, 64), [&](const tbb::blocked_range<int>& range) {
    Eigen::MatrixXd M(D, D);
    Eigen::VectorXd gv(D);
    for (int c = range.begin(); c < range.end(); ++c) {
      M.setZero();
      gv.setZero();
      for (int k = diag_begin_[c]; k < diag_begin_[c + 1]; ++k) {
        const Contribution& ct = diag_contrib_[k];
        const double* base = factor_blocks_.data() + static_cast<std::size_t>(ct.factor) * stride_;
        M += Eigen::Map<const Eigen::MatrixXd>(base + ct.slot * DD, D, D);
        gv += Eigen::Map<const Eigen::VectorXd>(base + 3 * DD + ct.slot * D, D);
      }
      g_.segment(c * D, D) = gv;
      const int blocks = offdiag_begin_[c + 1] - offdiag_begin_[c];
      for (int b = 0; b < D; ++b) {
        const int start = outer[c * D + b] + D * blocks;
        for (int a = 0; a <= b; ++a) undamped_[start + a] = M(a, b);
        diag_[c * D + b] = M(b, b);
      }
      for (int o = offdiag_begin_[c]; o < offdiag_begin_[c + 1]; ++o) {
        M.setZero();
        for (int k = offdiag_contrib_begin_[o]; k < offdiag_contrib_begin_[o + 1]; ++k) {
          const Contribution& ct = offdiag_contrib_[k];
          const Eigen::Map<const Eigen::MatrixXd> Hij(
              factor_blocks_.data() + static_cast<std::size_t>(ct.factor) * stride_ + 2 * DD, D, D);
          if (ct.slot == 2) M += Hij;
          else M += Hij.transpose();
        }
        const int index = o - offdiag_begin_[c];
        for (int b = 0; b < D; ++b) {
          const int start = outer[c * D + b] + D * index;
          for (int a = 0; a < D; ++a) undamped_[start + a] = M(a, b);
        }
      }
    }
  });
}

bool BlockNormalEquations::solve(double lambda, double min_diagonal, double max_diagonal, Eigen::VectorXd& dx) {
  double* values = H_.valuePtr();
  std::copy(undamped_.begin(), undamped_.end(), values);
  const int* outer = H_.outerIndexPtr();
  const int N = n_ * D_;
  // Each column ends with its diagonal entry (see the layout in the constructor).
  for (int k = 0; k < N; ++k) values[outer[k + 1] - 1] += lambda * std::clamp(diag_[k], min_diagonal, max_diagonal);
  if (!cholesky_->factorize(H_)) return false;
  dx = cholesky_->solve(-g_);
  return dx.allFinite();
}

}  // namespace mapstation::posegraph::detail
