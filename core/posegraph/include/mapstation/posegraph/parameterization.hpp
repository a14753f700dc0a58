#pragma once
// How a vertex's pose is stored and updated by the optimizer. All three share the translation
// t (world frame, additive update) and differ in the rotation:
//  - TaitBryan:  (om, fi, ka), R = Rx(om) Ry(fi) Rz(ka) (HDMapping's convention), additive update;
//  - Quaternion: unit q, local update q <- q * Exp(dphi) (3 parameters per step, no normalization
//                drift, no singularity);
//  - Rodrigues:  r (angle-axis), R = Exp(r), additive update, r re-wrapped into |r| <= pi.
// The Jacobians are chained: d e / d param = (d e / d body perturbation) * P(param), with the body
// perturbation t' = t + R dt, R' = R Exp(dphi) used by residuals.hpp. P = diag(R^T, M(rot)).
#include <Eigen/Core>
#include <optional>
#include <string>

#include "mapstation/geometry/se3.hpp"

namespace mapstation::posegraph {

enum class Parameterization { TaitBryan, Quaternion, Rodrigues };
const char* parameterizationName(Parameterization p);  // "tait-bryan", "quaternion", "rodrigues"
std::optional<Parameterization> parameterizationFromName(const std::string& name);

// A pose in one parameterization: the rotation matrix is cached next to its parameters.
struct ParameterizedPose {
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d angles = Eigen::Vector3d::Zero();  // TaitBryan (om, fi, ka) or Rodrigues r
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();  // Quaternion
};

ParameterizedPose parameterize(const geometry::Pose3& T, Parameterization p);
geometry::Pose3 toPose(const ParameterizedPose& x);
// x <- x [+] delta, delta = (dt (world), d rotation parameters or dphi for the quaternion).
void applyUpdate(ParameterizedPose& x, const geometry::Vector6d& delta, Parameterization p);
// M(rot): body angular perturbation per unit change of the rotation parameters
// (identity for the quaternion's local update).
Eigen::Matrix3d rotationParameterJacobian(const ParameterizedPose& x, Parameterization p);
// P = diag(R^T, M): d (body perturbation) / d (update parameters), so d e / d param = J_body * P.
geometry::Matrix6d perturbationJacobian(const ParameterizedPose& x, Parameterization p);

}  // namespace mapstation::posegraph
