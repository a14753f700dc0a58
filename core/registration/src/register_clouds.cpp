#include "mapstation/registration/register_clouds.hpp"

#include <chrono>
#include <algorithm>
#include <cmath>

#include "mapstation/registration/preprocessing.hpp"

namespace mapstation::registration {

const char* registrationMethodName(RegistrationMethod method) {
  switch (method) {
    case RegistrationMethod::Icp: return "icp";
    case RegistrationMethod::PlaneIcp: return "plane-icp";
    case RegistrationMethod::Ndt: return "ndt";
  }
  return "?";
}

std::optional<RegistrationMethod> registrationMethodFromName(const std::string& name) {
  for (auto m : {RegistrationMethod::Icp, RegistrationMethod::PlaneIcp, RegistrationMethod::Ndt}) {
    if (name == registrationMethodName(m)) return m;
  }
  return std::nullopt;
}

std::string RegistrationOptions::validate() const {
  if (!(voxel_size >= 0.0) || !std::isfinite(voxel_size)) return "voxel_size must be 0 (no downsampling) or positive";
  if (!(min_range >= 0.0) || !std::isfinite(min_range)) return "min_range must be 0 or positive";
  if (!(max_range >= 0.0) || !std::isfinite(max_range)) return "max_range must be 0 (no limit) or positive";
  if (max_range > 0.0 && max_range <= min_range) return "max_range must exceed min_range";
  if (normal_neighbours < 3) return "normal_neighbours must be at least 3";
  if (threads < 0) return "threads must be 0 (all cores) or positive";
  if (method == RegistrationMethod::Ndt) return ndt.validate();
  return icp.validate();
}

std::vector<Eigen::Vector3d> preprocessForRegistration(const std::vector<Eigen::Vector3d>& points,
                                                       const RegistrationOptions& options) {
  const bool crop = options.min_range > 0.0 || options.max_range > 0.0;
  if (!crop) return voxelDownsample(points, options.voxel_size, options.threads);
  return voxelDownsample(filterRange(points, options.min_range, options.max_range, options.threads),
                         options.voxel_size, options.threads);
}

std::vector<Eigen::Vector3d> preprocessTargetForRegistration(const std::vector<Eigen::Vector3d>& points,
                                                             const RegistrationOptions& options) {
  if (options.method != RegistrationMethod::Ndt) return preprocessForRegistration(points, options);
  // NDT's cells need several target points each: its target is downsampled more finely.
  RegistrationOptions target_options = options;
  target_options.voxel_size = std::min(options.voxel_size, options.ndt.target_voxel_size);
  return preprocessForRegistration(points, target_options);
}

RegistrationResult registerPreprocessed(const std::vector<Eigen::Vector3d>& source,
                                        const std::vector<Eigen::Vector3d>& target,
                                        const geometry::Pose3& initial_guess, const RegistrationOptions& options) {
  using Clock = std::chrono::steady_clock;
  RegistrationResult result;
  result.method = registrationMethodName(options.method);
  result.T_target_source = initial_guess;
  if (std::string problem = options.validate(); !problem.empty()) {
    result.status = RegistrationStatus::InvalidOptions;
    result.message = problem;
    return result;
  }
  const auto start = Clock::now();
  if (options.method == RegistrationMethod::Ndt) {
    NdtOptions ndt = options.ndt;
    ndt.threads = options.threads;
    const NdtTarget prepared(target, ndt);
    const double prepare_ms = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
    result = alignNdt(source, prepared, initial_guess, ndt);
    result.preprocessing_ms = prepare_ms;
    return result;
  }
  IcpOptions icp = options.icp;
  icp.threads = options.threads;
  icp.variant = options.method == RegistrationMethod::PlaneIcp ? IcpVariant::PointToPlane : IcpVariant::PointToPoint;
  const IcpTarget prepared(target, icp.variant == IcpVariant::PointToPlane, options.normal_neighbours, options.threads);
  const double prepare_ms = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
  result = alignIcp(source, prepared, initial_guess, icp);
  result.preprocessing_ms = prepare_ms;
  return result;
}

RegistrationResult registerClouds(const std::vector<Eigen::Vector3d>& source, const std::vector<Eigen::Vector3d>& target,
                                  const geometry::Pose3& initial_guess, const RegistrationOptions& options) {
  using Clock = std::chrono::steady_clock;
  if (std::string problem = options.validate(); !problem.empty()) {
    RegistrationResult result;
    result.method = registrationMethodName(options.method);
    result.T_target_source = initial_guess;
    result.status = RegistrationStatus::InvalidOptions;
    result.message = problem;
    return result;
  }
  const auto start = Clock::now();
  const std::vector<Eigen::Vector3d> src = preprocessForRegistration(source, options);
  const std::vector<Eigen::Vector3d> tgt = preprocessTargetForRegistration(target, options);
  const double downsample_ms = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
  RegistrationResult result = registerPreprocessed(src, tgt, initial_guess, options);
  result.preprocessing_ms += downsample_ms;
  return result;
}

}  // namespace mapstation::registration
