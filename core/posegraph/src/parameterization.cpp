#include "mapstation/posegraph/parameterization.hpp"

#include <cmath>

#include "mapstation/geometry/so3_jacobians.hpp"

namespace mapstation::posegraph {

const char* parameterizationName(Parameterization p) {
  switch (p) {
    case Parameterization::TaitBryan: return "tait-bryan";
    case Parameterization::Quaternion: return "quaternion";
    case Parameterization::Rodrigues: return "rodrigues";
  }
  return "quaternion";
}

std::optional<Parameterization> parameterizationFromName(const std::string& name) {
  if (name == "tait-bryan") return Parameterization::TaitBryan;
  if (name == "quaternion") return Parameterization::Quaternion;
  if (name == "rodrigues") return Parameterization::Rodrigues;
  return std::nullopt;
}

ParameterizedPose parameterize(const geometry::Pose3& T, Parameterization p) {
  ParameterizedPose x;
  x.t = T.translation();
  x.R = geometry::nearestRotation(T.linear());
  switch (p) {
    case Parameterization::TaitBryan: {
      const geometry::TaitBryan a = geometry::taitBryanFromRotation(x.R);
      x.angles = {a.om, a.fi, a.ka};
      x.R = geometry::rotationFromTaitBryan(a);
      break;
    }
    case Parameterization::Quaternion:
      x.q = Eigen::Quaterniond(x.R).normalized();
      x.R = x.q.toRotationMatrix();
      break;
    case Parameterization::Rodrigues:
      x.angles = geometry::rodriguesFromRotation(x.R);
      x.R = geometry::rotationFromRodrigues(x.angles);
      break;
  }
  return x;
}

geometry::Pose3 toPose(const ParameterizedPose& x) { return geometry::makePose(x.R, x.t); }

void applyUpdate(ParameterizedPose& x, const geometry::Vector6d& delta, Parameterization p) {
  x.t += delta.head<3>();
  const Eigen::Vector3d d = delta.tail<3>();
  switch (p) {
    case Parameterization::TaitBryan:
      x.angles += d;
      x.R = geometry::rotationFromTaitBryan({x.angles.x(), x.angles.y(), x.angles.z()});
      break;
    case Parameterization::Quaternion: {
      // Local (right) update: the step lives in the tangent space at q, so q stays unit and the
      // update has 3 degrees of freedom like the rotation itself.
      const double angle = d.norm();
      Eigen::Quaterniond dq;
      if (angle < 1e-12) {
        dq = Eigen::Quaterniond(1.0, 0.5 * d.x(), 0.5 * d.y(), 0.5 * d.z());
      } else {
        dq = Eigen::Quaterniond(Eigen::AngleAxisd(angle, d / angle));
      }
      x.q = (x.q * dq).normalized();
      x.R = x.q.toRotationMatrix();
      break;
    }
    case Parameterization::Rodrigues:
      x.angles += d;
      x.R = geometry::rotationFromRodrigues(x.angles);
      // Past pi the same rotation has a shorter vector; re-wrapping keeps M(r) well conditioned.
      if (x.angles.norm() > M_PI) x.angles = geometry::rodriguesFromRotation(x.R);
      break;
  }
}

Eigen::Matrix3d rotationParameterJacobian(const ParameterizedPose& x, Parameterization p) {
  switch (p) {
    case Parameterization::Quaternion: return Eigen::Matrix3d::Identity();
    case Parameterization::TaitBryan: {
      // R = Rx(om) Ry(fi) Rz(ka): R^T dR/d ka = [e_z]x, R^T dR/d fi = [Rz^T e_y]x,
      // R^T dR/d om = [(Ry Rz)^T e_x]x. The columns are those three axes.
      const double cf = std::cos(x.angles.y()), sf = std::sin(x.angles.y());
      const double ck = std::cos(x.angles.z()), sk = std::sin(x.angles.z());
      Eigen::Matrix3d M;
      M << cf * ck, sk, 0.0,
          -cf * sk, ck, 0.0,
           sf, 0.0, 1.0;
      return M;
    }
    case Parameterization::Rodrigues: {
      // The right Jacobian of SO(3): Exp(r + dr) = Exp(r) Exp(Jr(r) dr).
      return geometry::so3RightJacobian(x.angles);
    }
  }
  return Eigen::Matrix3d::Identity();
}

geometry::Matrix6d perturbationJacobian(const ParameterizedPose& x, Parameterization p) {
  geometry::Matrix6d P = geometry::Matrix6d::Zero();
  P.topLeftCorner<3, 3>() = x.R.transpose();  // t' = t + dt_world = t + R dt_body
  P.bottomRightCorner<3, 3>() = rotationParameterJacobian(x, p);
  return P;
}

}  // namespace mapstation::posegraph
