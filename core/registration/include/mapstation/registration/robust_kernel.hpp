#pragma once
// Robust kernels for iteratively reweighted least squares: each residual of norm r gets the
// weight w(r) = rho'(r^2) so outliers (wrong correspondences, moved objects) pull less. The
// kernels themselves are geometry's (robust_kernel.hpp there); registration minimises
// (1/2) sum rho, so its cost is half of geometry::robustRho.
#include <optional>
#include <string>

#include "mapstation/geometry/robust_kernel.hpp"

namespace mapstation::registration {

using geometry::RobustKernelType;
using geometry::robustKernelName;  // "none", "huber", "cauchy", "tukey"
// The kernels registration offers: none, huber, cauchy, tukey.
std::optional<RobustKernelType> robustKernelFromName(const std::string& name);

struct RobustKernel {
  RobustKernelType type = RobustKernelType::Huber;
  double scale = 0.1;  // residual norm (metres for ICP) where the kernel starts to down-weight

  // IRLS weight for a residual of squared norm s: rho'(s), 1 for None.
  double weight(double squared_residual) const;
  // The robust cost of that residual: rho(s) / 2 (s/2 for None).
  double cost(double squared_residual) const;
};

}  // namespace mapstation::registration
