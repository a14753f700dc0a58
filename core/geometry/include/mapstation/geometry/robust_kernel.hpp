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
#include <cmath>
#include <optional>
#include <string>

namespace mapstation::geometry {

enum class RobustKernelType { None, Huber, Cauchy, Tukey, GemanMcClure };

// "none", "huber", "cauchy", "tukey", "geman_mcclure".
const char* robustKernelName(RobustKernelType type);
std::optional<RobustKernelType> robustKernelFromName(const std::string& name);

// rho(s) and rho'(s) of the table above, s = squared residual norm, scale = c > 0 (unused by none).
// Inline: the solvers call them per residual with a fixed type, which the compiler then folds.
// The expressions are written in the order the four solvers had them, so each keeps its numbers
// bit for bit (the half-cost solvers multiply by 0.5, which is exact).
inline double robustRho(RobustKernelType type, double scale, double s) {
  const double c2 = scale * scale;
  switch (type) {
    case RobustKernelType::None: return s;
    case RobustKernelType::Huber: return s <= c2 ? s : 2.0 * scale * std::sqrt(s) - c2;
    case RobustKernelType::Cauchy: return c2 * std::log1p(s / c2);
    case RobustKernelType::Tukey: {
      if (s >= c2) return c2 / 3.0;
      const double u = 1.0 - s / c2;
      return c2 / 3.0 * (1.0 - u * u * u);
    }
    case RobustKernelType::GemanMcClure: return c2 * s / (c2 + s);
  }
  return s;
}

inline double robustWeight(RobustKernelType type, double scale, double s) {
  const double c2 = scale * scale;
  switch (type) {
    case RobustKernelType::None: return 1.0;
    case RobustKernelType::Huber: return s <= c2 ? 1.0 : scale / std::sqrt(s);
    case RobustKernelType::Cauchy: return 1.0 / (1.0 + s / c2);
    case RobustKernelType::Tukey: {
      if (s >= c2) return 0.0;
      const double u = 1.0 - s / c2;
      return u * u;
    }
    case RobustKernelType::GemanMcClure: {
      const double d = c2 + s;
      return (c2 * c2) / (d * d);
    }
  }
  return 1.0;
}


}  // namespace mapstation::geometry
