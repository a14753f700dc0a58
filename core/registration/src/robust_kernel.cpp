#include "mapstation/registration/robust_kernel.hpp"

#include <cmath>

namespace mapstation::registration {

const char* robustKernelName(RobustKernelType type) {
  switch (type) {
    case RobustKernelType::None: return "none";
    case RobustKernelType::Huber: return "huber";
    case RobustKernelType::Cauchy: return "cauchy";
    case RobustKernelType::Tukey: return "tukey";
  }
  return "?";
}

std::optional<RobustKernelType> robustKernelFromName(const std::string& name) {
  for (auto t : {RobustKernelType::None, RobustKernelType::Huber, RobustKernelType::Cauchy, RobustKernelType::Tukey}) {
    if (name == robustKernelName(t)) return t;
  }
  return std::nullopt;
}

// With s = r^2 and c = scale: weight(s) = rho'(s) * 2 so that None has weight 1 and cost s / 2.
double RobustKernel::weight(double s) const {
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
  }
  return 1.0;
}

double RobustKernel::cost(double s) const {
  const double c2 = scale * scale;
  switch (type) {
    case RobustKernelType::None: return 0.5 * s;
    case RobustKernelType::Huber: return s <= c2 ? 0.5 * s : scale * std::sqrt(s) - 0.5 * c2;
    case RobustKernelType::Cauchy: return 0.5 * c2 * std::log1p(s / c2);
    case RobustKernelType::Tukey: {
      if (s >= c2) return c2 / 6.0;
      const double u = 1.0 - s / c2;
      return c2 / 6.0 * (1.0 - u * u * u);
    }
  }
  return 0.5 * s;
}

}  // namespace mapstation::registration
