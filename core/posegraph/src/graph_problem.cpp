#include "graph_problem.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include "mapstation/posegraph/residuals.hpp"

namespace mapstation::posegraph::detail {
namespace {

// Sum over factors of (rho(s), s) with s = e' Omega e, in parallel. `error(f)` returns e.
template <class Factors, class ErrorFn>
double reduceCost(const Factors& factors, ErrorFn error, double* chi2) {
  using Pair = std::pair<double, double>;
  const Pair total = tbb::parallel_reduce(
      tbb::blocked_range<std::size_t>(0, factors.size(), 256), Pair{0.0, 0.0},
      [&](const tbb::blocked_range<std::size_t>& r, Pair acc) {
        for (std::size_t k = r.begin(); k < r.end(); ++k) {
          const auto& f = factors[k];
          const auto e = error(f);
          const double s = e.dot(f.omega * e);
          acc.first += f.kernel.rho(s);
          acc.second += s;
        }
        return acc;
      },
      [](Pair a, const Pair& b) {
        a.first += b.first;
        a.second += b.second;
        return a;
      });
  if (chi2) *chi2 = total.second;
  return total.first;
}

// Writes one factor's Hii, Hjj, Hij, gi, gj (IRLS weight w = rho'(s)).
template <int D>
void writeBlocks(const Factor<D>& f, const Eigen::Matrix<double, D, 1>& e, const Eigen::Matrix<double, D, D>& Ji,
                 const Eigen::Matrix<double, D, D>& Jj, double* out) {
  using Mat = Eigen::Matrix<double, D, D>;
  using Vec = Eigen::Matrix<double, D, 1>;
  const double s = e.dot(f.omega * e);
  const Mat W = f.kernel.weight(s) * f.omega;
  const Vec We = W * e;
  Eigen::Map<Mat> Hii(out), Hjj(out + D * D), Hij(out + 2 * D * D);
  Eigen::Map<Vec> gi(out + 3 * D * D), gj(out + 3 * D * D + D);
  if (f.fi >= 0) {
    const Mat WJi = W * Ji;
    Hii.noalias() = Ji.transpose() * WJi;
    gi.noalias() = Ji.transpose() * We;
    if (f.fj >= 0) Hij.noalias() = WJi.transpose() * Jj;
  }
  if (f.fj >= 0) {
    Hjj.noalias() = Jj.transpose() * (W * Jj);
    gj.noalias() = Jj.transpose() * We;
  }
}

class ProblemSE3 : public LeastSquaresProblem {
 public:
  ProblemSE3(const VertexLayout& layout, std::vector<Factor3> factors, const std::vector<Pose3>& poses,
             Parameterization p)
      : layout_(layout), factors_(std::move(factors)), p_(p) {
    x_.reserve(poses.size());
    for (const Pose3& T : poses) x_.push_back(parameterize(T, p));
    T_.resize(x_.size());
    for (std::size_t v = 0; v < x_.size(); ++v) T_[v] = toPose(x_[v]);
  }

  double cost(double* chi2) const override {
    const Pose3 identity = Pose3::Identity();
    return reduceCost(factors_, [&](const Factor3& f) {
      return errorSE3(f.Z_inv, f.vi >= 0 ? T_[f.vi] : identity, T_[f.vj]);
    }, chi2);
  }

  void linearize(BlockNormalEquations& equations) const override {
    // Per free vertex: d body perturbation / d parameters = diag(R^T, M(rotation)).
    M_.resize(x_.size());
    tbb::parallel_for(std::size_t{0}, x_.size(), [&](std::size_t v) {
      if (layout_.free_index[v] >= 0) M_[v] = rotationParameterJacobian(x_[v], p_);
    });
    const Pose3 identity = Pose3::Identity();
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, factors_.size(), 128), [&](const tbb::blocked_range<std::size_t>& r) {
      Matrix6d Ji, Jj;
      for (std::size_t k = r.begin(); k < r.end(); ++k) {
        const Factor3& f = factors_[k];
        const Pose3& Ti = f.vi >= 0 ? T_[f.vi] : identity;
        const Vector6d e = errorSE3(f.Z_inv, Ti, T_[f.vj], f.fi >= 0 ? &Ji : nullptr, f.fj >= 0 ? &Jj : nullptr);
        if (f.fi >= 0) chain(Ji, f.vi);
        if (f.fj >= 0) chain(Jj, f.vj);
        writeBlocks<6>(f, e, Ji, Jj, equations.factorBlocks(k));
      }
    });
  }

  void save() override { saved_ = x_; }
  void restore() override {
    x_ = saved_;
    for (std::size_t v = 0; v < x_.size(); ++v) T_[v] = toPose(x_[v]);
  }
  void apply(const Eigen::VectorXd& dx) override {
    tbb::parallel_for(std::size_t{0}, x_.size(), [&](std::size_t v) {
      const int k = layout_.free_index[v];
      if (k < 0) return;
      applyUpdate(x_[v], dx.segment<6>(6 * k), p_);
      T_[v] = toPose(x_[v]);
    });
  }
  double stateNorm() const override {
    double sum = 0.0;
    for (std::size_t v = 0; v < x_.size(); ++v) {
      if (layout_.free_index[v] < 0) continue;
      sum += x_[v].t.squaredNorm() + (p_ == Parameterization::Quaternion ? 1.0 : x_[v].angles.squaredNorm());
    }
    return std::sqrt(sum);
  }
  std::vector<Pose3> poses() const { return T_; }

 private:
  void chain(Matrix6d& J, int v) const {
    J.leftCols<3>() = (J.leftCols<3>() * T_[v].linear().transpose()).eval();
    if (p_ != Parameterization::Quaternion) J.rightCols<3>() = (J.rightCols<3>() * M_[v]).eval();
  }

  const VertexLayout& layout_;
  std::vector<Factor3> factors_;
  Parameterization p_;
  std::vector<ParameterizedPose> x_, saved_;
  std::vector<Pose3> T_;
  mutable std::vector<Eigen::Matrix3d> M_;
};

class ProblemSE2 : public LeastSquaresProblem {
 public:
  ProblemSE2(const VertexLayout& layout, std::vector<Factor2> factors, std::vector<Pose2> poses)
      : layout_(layout), factors_(std::move(factors)), x_(std::move(poses)) {}

  double cost(double* chi2) const override {
    const Pose2 identity;
    return reduceCost(factors_, [&](const Factor2& f) {
      return errorSE2(f.Z_inv, f.vi >= 0 ? x_[f.vi] : identity, x_[f.vj]);
    }, chi2);
  }

  void linearize(BlockNormalEquations& equations) const override {
    const Pose2 identity;
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, factors_.size(), 256), [&](const tbb::blocked_range<std::size_t>& r) {
      Eigen::Matrix3d Ji, Jj;
      for (std::size_t k = r.begin(); k < r.end(); ++k) {
        const Factor2& f = factors_[k];
        const Eigen::Vector3d e = errorSE2(f.Z_inv, f.vi >= 0 ? x_[f.vi] : identity, x_[f.vj],
                                           f.fi >= 0 ? &Ji : nullptr, f.fj >= 0 ? &Jj : nullptr);
        writeBlocks<3>(f, e, Ji, Jj, equations.factorBlocks(k));
      }
    });
  }

  void save() override { saved_ = x_; }
  void restore() override { x_ = saved_; }
  void apply(const Eigen::VectorXd& dx) override {
    for (std::size_t v = 0; v < x_.size(); ++v) {
      const int k = layout_.free_index[v];
      if (k < 0) continue;
      x_[v].x += dx[3 * k];
      x_[v].y += dx[3 * k + 1];
      x_[v].theta = geometry::normalizeAngle(x_[v].theta + dx[3 * k + 2]);
    }
  }
  double stateNorm() const override {
    double sum = 0.0;
    for (std::size_t v = 0; v < x_.size(); ++v) {
      if (layout_.free_index[v] >= 0) sum += x_[v].x * x_[v].x + x_[v].y * x_[v].y + x_[v].theta * x_[v].theta;
    }
    return std::sqrt(sum);
  }
  const std::vector<Pose2>& poses() const { return x_; }

 private:
  const VertexLayout& layout_;
  std::vector<Factor2> factors_;
  std::vector<Pose2> x_, saved_;
};

}  // namespace

std::unique_ptr<LeastSquaresProblem> makeProblemSE3(const VertexLayout& layout, std::vector<Factor3> factors,
                                                    std::vector<Pose3> poses, Parameterization p) {
  return std::make_unique<ProblemSE3>(layout, std::move(factors), poses, p);
}

std::unique_ptr<LeastSquaresProblem> makeProblemSE2(const VertexLayout& layout, std::vector<Factor2> factors,
                                                    std::vector<Pose2> poses) {
  return std::make_unique<ProblemSE2>(layout, std::move(factors), std::move(poses));
}

std::vector<Pose3> posesSE3(const LeastSquaresProblem& problem) {
  return dynamic_cast<const ProblemSE3&>(problem).poses();
}

std::vector<Pose2> posesSE2(const LeastSquaresProblem& problem) {
  return dynamic_cast<const ProblemSE2&>(problem).poses();
}

}  // namespace mapstation::posegraph::detail
