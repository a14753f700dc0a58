#include "mapstation/geometry/robust_kernel.hpp"

#include <cmath>

namespace mapstation::geometry {

namespace {
constexpr RobustKernelType kAllKernels[] = {RobustKernelType::None, RobustKernelType::Huber, RobustKernelType::Cauchy,
                                            RobustKernelType::Tukey, RobustKernelType::GemanMcClure};
}  // namespace

const char* robustKernelName(RobustKernelType type) {
  switch (type) {
    case RobustKernelType::None: return "none";
    case RobustKernelType::Huber: return "huber";
    case RobustKernelType::Cauchy: return "cauchy";
    case RobustKernelType::Tukey: return "tukey";
    case RobustKernelType::GemanMcClure: return "geman_mcclure";
  }
  return "none";
}

std::optional<RobustKernelType> robustKernelFromName(const std::string& name) {
  for (RobustKernelType type : kAllKernels) {
    if (name == robustKernelName(type)) return type;
  }
  return std::nullopt;
}

// The expressions are written in the order the four solvers had them, so each keeps its numbers
// bit for bit (see the header: the half-cost solvers multiply by 0.5, which is exact).
double robustRho(RobustKernelType type, double scale, double s) {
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

double robustWeight(RobustKernelType type, double scale, double s) {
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
