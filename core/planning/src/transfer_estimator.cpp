#include "transfer_estimator.hpp"

namespace mapstation::planning {
namespace {

// Beyond this the geodesic lower bounds stop growing: the tour search links neighbouring cells,
// a far jump's estimate only has to be large, and one search per cell over the whole map was most
// of the transfer-cost phase on large maps.
constexpr float kGeodesicCutoffM = 10.f;

}  // namespace

TransferEstimator::TransferEstimator(const ConfigurationSpace& cs, const Decomposition& d, const NodeSet& nodes,
                                     const std::optional<Eigen::Vector2d>& start, const KinematicLimits& limits)
    : nodes_(nodes), limits_(limits), coarse_(cs.reachable, cs.resolution, 0.25, 40000) {
  ports_ = 2 * nodes.sweeps.size();
  exact_.resize(nodes.sweeps.size());
  cells_ = nodes.clusters.size();
  cell_of_node_.resize(nodes.sweeps.size());
  for (std::size_t c = 0; c < nodes.clusters.size(); ++c)
    for (int n : nodes.clusters[c]) cell_of_node_[n] = static_cast<int>(c);
  port_node_.resize(ports_);
  for (std::size_t n = 0; n < nodes.sweeps.size(); ++n) {
    port_node_[2 * n] = coarse_.nodeOf(nodes.sweeps[n].path.front());
    port_node_[2 * n + 1] = coarse_.nodeOf(nodes.sweeps[n].path.back());
  }
  geodesic_ = cells_ * ports_ <= 60'000'000;
  if (geodesic_) {
    // Cluster index -> decomposition cell (clusters skip empty cells).
    std::vector<std::vector<Eigen::Vector2d>> sources(cells_);
    std::vector<int> cluster_of_cell(d.cell_count, -1);
    for (std::size_t c = 0; c < nodes.clusters.size(); ++c) cluster_of_cell[nodes.sweeps[nodes.clusters[c][0]].cell] = static_cast<int>(c);
    const int w = cs.reachable.width, h = cs.reachable.height;
    for (int y = 0; y < h; ++y) {
      const int* row = d.label.data() + static_cast<std::size_t>(y) * w;
      for (int x = 0; x < w; ++x) {
        if (row[x] < 0) continue;
        const int c = cluster_of_cell[row[x]];
        if (c >= 0) sources[c].push_back(cs.centre(x, y));
      }
    }
    table_.resize(cells_ * ports_);
    for (std::size_t c = 0; c < cells_; ++c) {
      for (int n : nodes.clusters[c]) sources[c].push_back(nodes.sweeps[n].path.front());
      coarse_.distancesAt(sources[c], kGeodesicCutoffM, port_node_, table_.data() + c * ports_);
    }
  }
  if (start) {
    start_ = *start;
    start_table_.resize(ports_);
    coarse_.distancesAt({*start}, std::numeric_limits<float>::infinity(), port_node_, start_table_.data());
  }
}

}  // namespace mapstation::planning
