#include "synthetic_graphs.hpp"

#include <cmath>

#include "mapstation/geometry/rotation.hpp"

namespace mapstation::posegraph::test {

SyntheticGraph makeLoopGraph(int dimension, int laps, int per_lap, double sigma_t, double sigma_r,
                             double outlier_ratio, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  SyntheticGraph s;
  s.graph.dimension = dimension;
  const int n = laps * per_lap;
  for (int k = 0; k < n; ++k) {
    const double a = 2.0 * M_PI * k / per_lap;
    if (dimension == 3) {
      const Eigen::Vector3d t(10.0 * std::cos(a), 10.0 * std::sin(a), 0.5 * k / per_lap);
      const Eigen::Matrix3d R = geometry::rotationFromTaitBryan({0.05 * std::sin(3 * a), 0.05 * std::cos(2 * a), a + M_PI / 2});
      s.truth.poses3[k] = geometry::makePose(R, t);
    } else {
      s.truth.poses2[k] = Pose2(10.0 * std::cos(a), 10.0 * std::sin(a), geometry::normalizeAngle(a + M_PI / 2));
    }
  }
  Matrix6d info3 = Matrix6d::Zero();
  info3.diagonal() << Eigen::Vector3d::Constant(1.0 / (sigma_t * sigma_t)),
      Eigen::Vector3d::Constant(4.0 / (sigma_r * sigma_r));  // g2o's error is about half the angle
  Eigen::Matrix3d info2 = Eigen::Matrix3d::Zero();
  info2.diagonal() << 1.0 / (sigma_t * sigma_t), 1.0 / (sigma_t * sigma_t), 1.0 / (sigma_r * sigma_r);

  const auto addEdge = [&](int i, int j, bool outlier) {
    if (dimension == 3) {
      geometry::Vector6d xi;
      for (int r = 0; r < 3; ++r) xi[r] = sigma_t * noise(rng);
      for (int r = 3; r < 6; ++r) xi[r] = sigma_r * noise(rng);
      if (outlier) {
        for (int r = 0; r < 3; ++r) xi[r] += 8.0 * (uniform(rng) - 0.5);
        for (int r = 3; r < 6; ++r) xi[r] += 1.0 * (uniform(rng) - 0.5);
      }
      const Pose3 Z = geometry::relativePose(s.truth.poses3.at(i), s.truth.poses3.at(j)) *
                      geometry::makePose(geometry::rotationFromRodrigues(xi.tail<3>()), xi.head<3>());
      s.graph.addEdge(Edge3{i, j, Z, info3, std::nullopt, outlier ? "outlier" : (j == i + 1 ? "odometry" : "loop")});
    } else {
      Eigen::Vector3d xi(sigma_t * noise(rng), sigma_t * noise(rng), sigma_r * noise(rng));
      if (outlier) xi += Eigen::Vector3d(8.0 * (uniform(rng) - 0.5), 8.0 * (uniform(rng) - 0.5), uniform(rng) - 0.5);
      const Pose2 Z = geometry::relativePose(s.truth.poses2.at(i), s.truth.poses2.at(j)) * Pose2(xi.x(), xi.y(), xi.z());
      s.graph.addEdge(Edge2{i, j, Z, info2, std::nullopt, outlier ? "outlier" : (j == i + 1 ? "odometry" : "loop")});
    }
  };
  for (int k = 0; k + 1 < n; ++k) addEdge(k, k + 1, false);
  std::vector<int> loops;
  for (int k = 0; k + per_lap < n; k += 2) loops.push_back(k);
  const std::size_t outliers = static_cast<std::size_t>(std::round(outlier_ratio * loops.size()));
  std::vector<bool> is_outlier(loops.size(), false);
  for (std::size_t m = 0; m < outliers; ++m) is_outlier[(m * 7919 + seed) % loops.size()] = true;
  for (std::size_t m = 0; m < loops.size(); ++m) {
    if (is_outlier[m]) s.outlier_edges.push_back(s.graph.edgeCount());
    addEdge(loops[m], loops[m] + per_lap, is_outlier[m]);
  }
  s.graph.setFixed(0);
  // The odometry chain from the noisy odometry edges (the first n - 1 edges).
  if (dimension == 3) {
    s.odometry.poses3[0] = s.truth.poses3.at(0);
    for (int k = 0; k + 1 < n; ++k) s.odometry.poses3[k + 1] = s.odometry.poses3.at(k) * s.graph.edges3[k].measurement;
  } else {
    s.odometry.poses2[0] = s.truth.poses2.at(0);
    for (int k = 0; k + 1 < n; ++k) s.odometry.poses2[k + 1] = s.odometry.poses2.at(k) * s.graph.edges2[k].measurement;
  }
  return s;
}

double translationRmse(const Values& truth, const Values& estimate) {
  double sum = 0.0;
  std::size_t n = 0;
  for (const auto& [id, T] : truth.poses3) {
    sum += (T.translation() - estimate.poses3.at(id).translation()).squaredNorm();
    ++n;
  }
  for (const auto& [id, T] : truth.poses2) {
    const Pose2& E = estimate.poses2.at(id);
    sum += (T.x - E.x) * (T.x - E.x) + (T.y - E.y) * (T.y - E.y);
    ++n;
  }
  return n ? std::sqrt(sum / n) : 0.0;
}

}  // namespace mapstation::posegraph::test
