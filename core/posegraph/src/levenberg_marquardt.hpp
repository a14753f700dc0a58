#pragma once
// The Levenberg-Marquardt loop over any least-squares problem that can evaluate its cost,
// linearize into BlockNormalEquations and take / undo a step. Fills the Summary's iteration
// figures, timings and termination.
#include <Eigen/Core>

#include "block_normal_equations.hpp"
#include "mapstation/posegraph/optimizer.hpp"

namespace mapstation::posegraph::detail {

class LeastSquaresProblem {
 public:
  virtual ~LeastSquaresProblem() = default;
  // Robust cost at the current state; chi2 (kernels ignored) through the pointer.
  virtual double cost(double* chi2) const = 0;
  // Writes every factor's blocks at the current state.
  virtual void linearize(BlockNormalEquations& equations) const = 0;
  virtual void save() = 0;     // remember the current state
  virtual void restore() = 0;  // back to the remembered state
  virtual void apply(const Eigen::VectorXd& dx) = 0;
  virtual double stateNorm() const = 0;
};

void runLevenbergMarquardt(LeastSquaresProblem& problem, BlockNormalEquations& equations,
                           const OptimizerOptions& options, common::Progress* progress, Summary& summary);

}  // namespace mapstation::posegraph::detail
