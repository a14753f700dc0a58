#include "mapstation/registration/robust_kernel.hpp"

namespace mapstation::registration {

std::optional<RobustKernelType> robustKernelFromName(const std::string& name) {
  const auto type = geometry::robustKernelFromName(name);
  if (type == RobustKernelType::GemanMcClure) return std::nullopt;
  return type;
}

double RobustKernel::weight(double s) const { return geometry::robustWeight(type, scale, s); }

double RobustKernel::cost(double s) const { return 0.5 * geometry::robustRho(type, scale, s); }

}  // namespace mapstation::registration
