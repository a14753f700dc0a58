#include "mapstation/evaluation/path_length.hpp"

namespace mapstation::evaluation {

std::vector<double> cumulativePathLength(const geometry::Trajectory& trajectory) {
  std::vector<double> distances(trajectory.size(), 0.0);
  for (std::size_t i = 1; i < trajectory.size(); ++i) {
    distances[i] = distances[i - 1] +
                   (trajectory[i].pose.translation() - trajectory[i - 1].pose.translation()).norm();
  }
  return distances;
}

double pathLength(const geometry::Trajectory& trajectory) {
  const auto distances = cumulativePathLength(trajectory);
  return distances.empty() ? 0.0 : distances.back();
}

}  // namespace mapstation::evaluation
