#include "mapstation/posegraph/cost.hpp"

#include <stdexcept>

#include "mapstation/posegraph/residuals.hpp"

namespace mapstation::posegraph {
namespace {

template <class Map>
const auto& poseOf(const Map& poses, VertexId id) {
  const auto it = poses.find(id);
  if (it == poses.end()) throw std::invalid_argument("the values have no pose for vertex " + std::to_string(id));
  return it->second;
}

}  // namespace

std::vector<double> edgeChi2(const Graph& graph, const Values& values) {
  std::vector<double> chi2;
  if (graph.dimension == 3) {
    chi2.reserve(graph.edges3.size());
    for (const Edge3& e : graph.edges3) {
      const Vector6d r = errorSE3(e.measurement.inverse(), poseOf(values.poses3, e.from), poseOf(values.poses3, e.to));
      chi2.push_back(r.dot(e.information * r));
    }
  } else {
    chi2.reserve(graph.edges2.size());
    for (const Edge2& e : graph.edges2) {
      const Eigen::Vector3d r = errorSE2(e.measurement.inverse(), poseOf(values.poses2, e.from), poseOf(values.poses2, e.to));
      chi2.push_back(r.dot(e.information * r));
    }
  }
  return chi2;
}

double g2oChi2(const Graph& graph, const Values& values) {
  double sum = 0.0;
  for (double c : edgeChi2(graph, values)) sum += c;
  if (graph.dimension == 3) {
    for (const Prior3& p : graph.priors3) {
      const Vector6d r = errorSE3(p.measurement.inverse(), Pose3::Identity(), poseOf(values.poses3, p.id));
      sum += r.dot(p.information * r);
    }
  } else {
    for (const Prior2& p : graph.priors2) {
      const Eigen::Vector3d r = errorSE2(p.measurement.inverse(), Pose2(), poseOf(values.poses2, p.id));
      sum += r.dot(p.information * r);
    }
  }
  return sum;
}

SeSyncWeights seSyncWeights(const Matrix6d& information) {
  const Eigen::Matrix3d cov_t = information.topLeftCorner<3, 3>().inverse();
  const Eigen::Matrix3d cov_r = information.bottomRightCorner<3, 3>().inverse();
  return {3.0 / (2.0 * cov_r.trace()), 3.0 / cov_t.trace()};
}

SeSyncWeights seSyncWeights(const Eigen::Matrix3d& information) {
  const Eigen::Matrix2d cov_t = information.topLeftCorner<2, 2>().inverse();
  return {information(2, 2), 2.0 / cov_t.trace()};
}

double seSyncObjective(const Graph& graph, const Values& values) {
  double f = 0.0;
  if (graph.dimension == 3) {
    for (const Edge3& e : graph.edges3) {
      const Pose3& Ti = poseOf(values.poses3, e.from);
      const Pose3& Tj = poseOf(values.poses3, e.to);
      const SeSyncWeights w = seSyncWeights(e.information);
      f += w.kappa * (Tj.linear() - Ti.linear() * e.measurement.linear()).squaredNorm() +
           w.tau * (Tj.translation() - Ti.translation() - Ti.linear() * e.measurement.translation()).squaredNorm();
    }
  } else {
    for (const Edge2& e : graph.edges2) {
      const Eigen::Matrix3d Ti = poseOf(values.poses2, e.from).matrix();
      const Eigen::Matrix3d Tj = poseOf(values.poses2, e.to).matrix();
      const Eigen::Matrix3d Z = e.measurement.matrix();
      const SeSyncWeights w = seSyncWeights(e.information);
      const Eigen::Matrix2d Ri = Ti.topLeftCorner<2, 2>(), Rj = Tj.topLeftCorner<2, 2>();
      f += w.kappa * (Rj - Ri * Z.topLeftCorner<2, 2>()).squaredNorm() +
           w.tau * (Tj.topRightCorner<2, 1>() - Ti.topRightCorner<2, 1>() - Ri * Z.topRightCorner<2, 1>()).squaredNorm();
    }
  }
  return f;
}

}  // namespace mapstation::posegraph
