#pragma once
// The robust kernels of every least-squares solver (registration, odometry, refinement, pose
// graph): a residual of squared norm s gets the cost rho(s) and the IRLS weight rho'(s), so that
// outliers (wrong correspondences, moved objects, false loops) pull less.
//
// Convention (g2o's, without the 1/2): rho(s) ~ s for small s, so a residual far below the scale
// costs what plain least squares would, and the weight rho'(s) is 1 there. With c = scale:
//   none:          rho = s                                           w = 1
//   huber:         rho = s for s <= c^2, else 2 c sqrt(s) - c^2      w = 1, else c / sqrt(s)
//   cauchy:        rho = c^2 ln(1 + s / c^2)                         w = 1 / (1 + s / c^2)
//   tukey:         rho = c^2 / 3 (1 - (1 - s / c^2)^3), s < c^2      w = (1 - s / c^2)^2, else 0
//   geman_mcclure: rho = c^2 s / (c^2 + s)                           w = c^4 / (c^2 + s)^2
// Solvers that minimise (1/2) sum rho (registration's ICP/NDT, odometry) report 0.5 * robustRho;
// scaling by a power of two is exact in floating point, so they keep their numbers to the bit.
#include <optional>
#include <string>

namespace mapstation::geometry {

enum class RobustKernelType { None, Huber, Cauchy, Tukey, GemanMcClure };

// "none", "huber", "cauchy", "tukey", "geman_mcclure".
const char* robustKernelName(RobustKernelType type);
std::optional<RobustKernelType> robustKernelFromName(const std::string& name);

// rho(s) and rho'(s) of the table above, s = squared residual norm, scale = c > 0 (unused by none).
double robustRho(RobustKernelType type, double scale, double squared_residual);
double robustWeight(RobustKernelType type, double scale, double squared_residual);

}  // namespace mapstation::geometry
