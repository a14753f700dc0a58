#include "mapstation/geometry/robust_kernel.hpp"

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

}  // namespace mapstation::geometry
