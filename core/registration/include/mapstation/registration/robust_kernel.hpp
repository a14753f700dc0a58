#pragma once
// Robust kernels for iteratively reweighted least squares: each residual of norm r gets the
// weight w(r) = rho'(r^2) so outliers (wrong correspondences, moved objects) pull less.
#include <optional>
#include <string>

namespace mapstation::registration {

enum class RobustKernelType { None, Huber, Cauchy, Tukey };

const char* robustKernelName(RobustKernelType type);  // "none", "huber", "cauchy", "tukey"
std::optional<RobustKernelType> robustKernelFromName(const std::string& name);

struct RobustKernel {
  RobustKernelType type = RobustKernelType::Huber;
  double scale = 0.1;  // residual norm (metres for ICP) where the kernel starts to down-weight

  // IRLS weight for a residual of squared norm s.
  double weight(double squared_residual) const;
  // rho(s): the robust cost of that residual (s/2 for None).
  double cost(double squared_residual) const;
};

}  // namespace mapstation::registration
