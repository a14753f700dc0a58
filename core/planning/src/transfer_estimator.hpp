#pragma once
// Transfer-time estimates between the sweep ends of a decomposition, for the tour search.
// Private to the planner.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <optional>
#include <utility>
#include <vector>

#include "mapstation/planning/boustrophedon_decomposition.hpp"
#include "mapstation/planning/configuration_space.hpp"
#include "mapstation/planning/grid_paths.hpp"
#include "mapstation/planning/time_model.hpp"
#include "sweep_candidates.hpp"

namespace mapstation::planning {

// Transfer-time estimates between sweep ends: the largest of the straight distance and two
// coarse geodesic lower bounds (from the whole source cell to the target point and from the whole
// target cell to the source point), driven rest to rest.
class TransferEstimator {
 public:
  TransferEstimator(const ConfigurationSpace& cs, const Decomposition& d, const NodeSet& nodes,
                    const std::optional<Eigen::Vector2d>& start, const KinematicLimits& limits);

  double distance(int from, int to) const {
    const Eigen::Vector2d& a = nodes_.sweeps[from].path.back();
    const Eigen::Vector2d& b = nodes_.sweeps[to].path.front();
    double d = (a - b).norm();
    if (geodesic_) {
      const double g1 = table_[cell_of_node_[from] * ports_ + 2 * to];
      const double g2 = table_[cell_of_node_[to] * ports_ + 2 * from + 1];
      d = std::max({d, g1, g2});
      if (!std::isfinite(d)) d = 3.0 * (a - b).norm();
    }
    return d;
  }
  double time(int from, int to) const {
    // The solver asks for millions of transfers and only the tour's few have exact times: a short
    // list per source node is much cheaper to scan than a hash lookup (a profile's 9 %).
    for (const auto& [t, seconds] : exact_[from]) if (t == to) return seconds;
    return restToRestTime(distance(from, to), limits_);
  }
  // Replaces the estimate of a transfer by the time of the real collision-free path.
  void setExact(int from, int to, double seconds) {
    for (auto& [t, s] : exact_[from]) if (t == to) { s = seconds; return; }
    exact_[from].emplace_back(to, seconds);
  }
  bool hasExact(int from, int to) const {
    for (const auto& e : exact_[from]) if (e.first == to) return true;
    return false;
  }
  double startTime(int to) const {
    if (!start_) return 0.0;
    double d = (*start_ - nodes_.sweeps[to].path.front()).norm();
    const double g = start_table_[2 * to];
    d = std::isfinite(g) ? std::max(d, g) : 3.0 * d;
    return restToRestTime(d, limits_);
  }
  bool geodesic() const { return geodesic_; }

 private:
  std::vector<std::vector<std::pair<int, double>>> exact_;  // per source node: (target node, seconds)
  const NodeSet& nodes_;
  KinematicLimits limits_;
  CoarseDistances coarse_;
  std::size_t ports_ = 0, cells_ = 0;
  std::vector<int> cell_of_node_, port_node_;
  std::vector<float> table_, start_table_;
  std::optional<Eigen::Vector2d> start_;
  bool geodesic_ = false;
};

}  // namespace mapstation::planning
