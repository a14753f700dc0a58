#include "mapstation/evaluation/alignment.hpp"

#include <Eigen/SVD>

#include "mapstation/evaluation/evaluation_error.hpp"

namespace mapstation::evaluation {

const char* alignmentModeName(AlignmentMode mode) {
  switch (mode) {
    case AlignmentMode::None: return "none";
    case AlignmentMode::SE3: return "se3";
    case AlignmentMode::Sim3: return "sim3";
  }
  return "?";
}

std::optional<AlignmentMode> alignmentModeFromName(const std::string& name) {
  if (name == "none") return AlignmentMode::None;
  if (name == "se3") return AlignmentMode::SE3;
  if (name == "sim3") return AlignmentMode::Sim3;
  return std::nullopt;
}

geometry::Pose3 Alignment::apply(const geometry::Pose3& pose) const {
  geometry::Pose3 out = geometry::Pose3::Identity();
  out.linear() = transform.linear() * pose.linear();
  out.translation() = scale * (transform.linear() * pose.translation()) + transform.translation();
  return out;
}

geometry::Trajectory Alignment::apply(const geometry::Trajectory& trajectory) const {
  geometry::Trajectory out = trajectory;
  for (auto& stamped : out) stamped.pose = apply(stamped.pose);
  return out;
}

Alignment umeyamaAlignment(const std::vector<Eigen::Vector3d>& source,
                           const std::vector<Eigen::Vector3d>& target, bool with_scale) {
  if (source.size() != target.size()) {
    throw EvaluationError("alignment needs as many source as target points (" +
                          std::to_string(source.size()) + " vs " + std::to_string(target.size()) + ")");
  }
  if (source.empty()) throw EvaluationError("alignment needs at least one point pair");
  const double n = static_cast<double>(source.size());

  // Umeyama eq. (34)-(38): means, variance of the source and the cross-covariance.
  Eigen::Vector3d mean_source = Eigen::Vector3d::Zero(), mean_target = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < source.size(); ++i) {
    mean_source += source[i];
    mean_target += target[i];
  }
  mean_source /= n;
  mean_target /= n;
  double variance_source = 0.0;
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < source.size(); ++i) {
    const Eigen::Vector3d x = source[i] - mean_source;
    variance_source += x.squaredNorm();
    covariance += (target[i] - mean_target) * x.transpose();
  }
  variance_source /= n;
  covariance /= n;

  // Eq. (39)-(40): R = U S V^T, with S flipping the last axis when U V^T would be a reflection.
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(covariance, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d S = Eigen::Matrix3d::Identity();
  if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0.0) S(2, 2) = -1.0;
  const Eigen::Matrix3d R = svd.matrixU() * S * svd.matrixV().transpose();
  const Eigen::Vector3d singular = svd.singularValues();

  Alignment a;
  a.pairs_used = source.size();
  // Rank < 2: positions on a line (or a point), the rotation about it is arbitrary.
  a.degenerate = !(singular(1) > 1e-12 * std::max(singular(0), 1e-300));
  if (with_scale) {
    if (!(variance_source > 0.0)) {
      throw EvaluationError("scale alignment impossible: all estimated positions coincide");
    }
    // Eq. (42): c = tr(D S) / sigma_x^2.
    a.scale = singular.dot(S.diagonal()) / variance_source;
    if (!(a.scale > 0.0)) throw EvaluationError("scale alignment failed: estimated scale is not positive");
  }
  a.transform.linear() = R;
  a.transform.translation() = mean_target - a.scale * R * mean_source;  // eq. (41)
  a.mode = with_scale ? AlignmentMode::Sim3 : AlignmentMode::SE3;
  return a;
}

Alignment alignTrajectory(const geometry::Trajectory& reference,
                          const geometry::Trajectory& estimate, AlignmentMode mode) {
  if (reference.size() != estimate.size()) {
    throw EvaluationError("alignment needs associated trajectories of equal size (" +
                          std::to_string(reference.size()) + " vs " + std::to_string(estimate.size()) + ")");
  }
  if (mode == AlignmentMode::None) {
    Alignment identity;
    identity.pairs_used = reference.size();
    return identity;
  }
  std::vector<Eigen::Vector3d> source(estimate.size()), target(reference.size());
  for (std::size_t i = 0; i < estimate.size(); ++i) {
    source[i] = estimate[i].pose.translation();
    target[i] = reference[i].pose.translation();
  }
  return umeyamaAlignment(source, target, mode == AlignmentMode::Sim3);
}

}  // namespace mapstation::evaluation
