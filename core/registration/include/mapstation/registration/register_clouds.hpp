#pragma once
// The front door for the common case (the GUI's "Align" button, the loops step, `mapstation
// register`): raw clouds in, the preprocessing and method picked by one options struct, one
// RegistrationResult out with the preprocessing time included.
#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "mapstation/geometry/se3.hpp"
#include "mapstation/registration/icp.hpp"
#include "mapstation/registration/ndt.hpp"
#include "mapstation/registration/registration_result.hpp"

namespace mapstation::registration {

enum class RegistrationMethod { Icp, PlaneIcp, Ndt };
const char* registrationMethodName(RegistrationMethod method);  // "icp", "plane-icp", "ndt"
std::optional<RegistrationMethod> registrationMethodFromName(const std::string& name);

struct RegistrationOptions {
  RegistrationMethod method = RegistrationMethod::PlaneIcp;
  // Both clouds are downsampled to one point per voxel of this edge (metres); 0 keeps every point.
  double voxel_size = 0.25;
  // Points nearer than min_range or farther than max_range (0 = no limit) from their sensor are
  // dropped first: the robot itself and far, sparse returns.
  double min_range = 0.0;
  double max_range = 0.0;
  // Neighbours for the target normals of point-to-plane ICP.
  int normal_neighbours = 10;
  IcpOptions icp;  // for Icp and PlaneIcp (its variant is set from `method`)
  NdtOptions ndt;  // for Ndt
  // Overrides icp.threads and ndt.threads; 0 = all cores.
  int threads = 1;

  std::string validate() const;  // "" when valid, else names the field
};

// Registers `source` onto `target` from `initial_guess` (T_target_source, mapping source points
// into the target frame). Invalid options give status InvalidOptions (no throw), so a GUI button
// can show the message.
RegistrationResult registerClouds(const std::vector<Eigen::Vector3d>& source, const std::vector<Eigen::Vector3d>& target,
                                  const geometry::Pose3& initial_guess, const RegistrationOptions& options);

// The preprocessing registerClouds applies to each cloud: range filter, then voxel downsampling
// (of the source at voxel_size; of the target too, except for NDT: ndt.target_voxel_size if finer).
std::vector<Eigen::Vector3d> preprocessForRegistration(const std::vector<Eigen::Vector3d>& points,
                                                       const RegistrationOptions& options);
std::vector<Eigen::Vector3d> preprocessTargetForRegistration(const std::vector<Eigen::Vector3d>& points,
                                                             const RegistrationOptions& options);

// Registration of already preprocessed clouds (what registerClouds calls after preprocessing);
// the loop proposal uses it to reuse each scan's preprocessed cloud over several pairs.
RegistrationResult registerPreprocessed(const std::vector<Eigen::Vector3d>& source,
                                        const std::vector<Eigen::Vector3d>& target,
                                        const geometry::Pose3& initial_guess, const RegistrationOptions& options);

}  // namespace mapstation::registration
