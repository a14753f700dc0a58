#include "mapstation/posegraph/initialization.hpp"

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <algorithm>
#include <deque>
#include <map>
#include <stdexcept>
#include <unordered_map>

#include "mapstation/posegraph/cost.hpp"
#include "mapstation/posegraph/information.hpp"

namespace mapstation::posegraph {
namespace {

template <class PoseMap>
const auto* findPose(const PoseMap& poses, VertexId id) {
  const auto it = poses.find(id);
  return it == poses.end() ? nullptr : &it->second;
}

// Pose3{} (an Isometry3d) is uninitialized, so identities come from here.
Pose2 identityOf(Pose2*) { return Pose2(); }
Pose3 identityOf(Pose3*) { return Pose3::Identity(); }

// The anchors: every fixed vertex, else the lowest id; at their pose in `anchor_values`, else
// at the identity.
template <class Pose, class PoseMap>
std::map<VertexId, Pose> anchorsOf(const Graph& graph, const PoseMap& anchor_values) {
  std::map<VertexId, Pose> anchors;
  for (const auto& [id, fixed] : graph.vertices) {
    if (!fixed) continue;
    const auto* pose = findPose(anchor_values, id);
    anchors.emplace(id, pose ? *pose : identityOf(static_cast<Pose*>(nullptr)));
  }
  if (anchors.empty() && !graph.vertices.empty()) {
    const VertexId first = graph.vertices.begin()->first;
    const auto* pose = findPose(anchor_values, first);
    anchors.emplace(first, pose ? *pose : identityOf(static_cast<Pose*>(nullptr)));
  }
  return anchors;
}

template <class Pose, class Edge, class PoseMap>
std::map<VertexId, Pose> spanningTree(const Graph& graph, const std::vector<Edge>& edges, const PoseMap& anchor_values) {
  std::map<VertexId, Pose> poses;
  for (const auto& [id, pose] : anchorsOf<Pose>(graph, anchor_values)) poses[id] = pose;
  std::unordered_map<VertexId, std::vector<std::size_t>> incident;
  for (std::size_t k = 0; k < edges.size(); ++k) {
    incident[edges[k].from].push_back(k);
    incident[edges[k].to].push_back(k);
  }
  // Pose of the other end of edge k seen from `id`.
  const auto propagate = [&](VertexId id, std::size_t k) -> std::pair<VertexId, Pose> {
    const Edge& e = edges[k];
    if (e.from == id) return {e.to, poses.at(id) * e.measurement};
    return {e.from, poses.at(id) * e.measurement.inverse()};
  };
  // 1. The odometry chain: consecutive ids in increasing order, from whatever is known.
  VertexId previous = 0;
  bool has_previous = false;
  for (const auto& [id, fixed] : graph.vertices) {
    if (has_previous && poses.count(previous) && !poses.count(id)) {
      for (std::size_t k : incident[previous]) {
        const Edge& e = edges[k];
        if ((e.from == previous && e.to == id) || (e.to == previous && e.from == id)) {
          poses[id] = propagate(previous, k).second;
          break;
        }
      }
    }
    previous = id;
    has_previous = true;
  }
  // 2. A breadth-first spanning tree from everything known, for the rest (chain gaps).
  std::deque<VertexId> queue;
  for (const auto& [id, pose] : poses) queue.push_back(id);
  while (!queue.empty()) {
    const VertexId id = queue.front();
    queue.pop_front();
    for (std::size_t k : incident[id]) {
      const auto [other, pose] = propagate(id, k);
      if (poses.count(other)) continue;
      poses[other] = pose;
      queue.push_back(other);
    }
  }
  if (poses.size() < graph.vertices.size()) {
    VertexId missing = 0;
    for (const auto& [id, fixed] : graph.vertices) {
      if (!poses.count(id)) {
        missing = id;
        break;
      }
    }
    throw std::invalid_argument("the graph is not connected: " + std::to_string(graph.vertices.size() - poses.size()) +
                                " vertices (e.g. " + std::to_string(missing) +
                                ") cannot be reached from the anchor; fix a vertex in each part");
  }
  return poses;
}

// Weighted linear least squares over unknown blocks x_v (size d, nrhs right-hand sides) with
// residuals x_j - M x_i (rotations) or x_j - x_i - c (translations); known vertices go to the
// right-hand side. Returns the unknowns, d rows per vertex in `unknown` order.
class LinearBlockSystem {
 public:
  LinearBlockSystem(int d, int nrhs, int unknowns) : d_(d), b_(Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(unknowns) * d, nrhs)) {}
  // Residual x_j - M x_i - c (c: d x nrhs), weight w; pass -1 for a known end with value xi / xj.
  void add(int i, int j, const Eigen::MatrixXd& M, const Eigen::MatrixXd& c, double w, const Eigen::MatrixXd& xi,
           const Eigen::MatrixXd& xj) {
    // Normal equations of w |x_j - M x_i - c|^2: H_jj += w I, H_ii += w M'M, H_ij += -w M',
    // b_j += w (c + M x_i) when i is known, b_i += w M'(x_j - c) when j is known, and
    // b_j += w c, b_i -= w M' c when both are unknown.
    const Eigen::MatrixXd MtM = M.transpose() * M;
    if (j >= 0) {
      addBlock(j, j, w * Eigen::MatrixXd::Identity(d_, d_));
      b_.middleRows(j * d_, d_) += w * (i >= 0 ? c : Eigen::MatrixXd(c + M * xi));
    }
    if (i >= 0) {
      addBlock(i, i, w * MtM);
      b_.middleRows(i * d_, d_) += w * M.transpose() * (j >= 0 ? Eigen::MatrixXd(-c) : Eigen::MatrixXd(xj - c));
    }
    if (i >= 0 && j >= 0) {
      addBlock(i, j, -w * M.transpose());
      addBlock(j, i, -w * M);
    }
  }
  Eigen::MatrixXd solve(const char* what) {
    const Eigen::Index n = b_.rows();
    Eigen::SparseMatrix<double> H(n, n);
    H.setFromTriplets(triplets_.begin(), triplets_.end());
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(H);
    if (ldlt.info() != Eigen::Success) throw std::invalid_argument(std::string("chordal initialization: the ") + what + " system is singular");
    Eigen::MatrixXd x = ldlt.solve(b_);
    if (!x.allFinite()) throw std::invalid_argument(std::string("chordal initialization: the ") + what + " system is singular");
    return x;
  }

 private:
  void addBlock(int r, int c, const Eigen::MatrixXd& block) {
    for (int a = 0; a < d_; ++a) {
      for (int b = 0; b < d_; ++b) {
        if (block(a, b) != 0.0) triplets_.emplace_back(r * d_ + a, c * d_ + b, block(a, b));
      }
    }
  }
  int d_;
  Eigen::MatrixXd b_;
  std::vector<Eigen::Triplet<double>> triplets_;
};

struct UnknownIndex {
  std::unordered_map<VertexId, int> index;  // -1 for anchors
  int count = 0;
};

template <class Anchors>
UnknownIndex unknownIndex(const Graph& graph, const Anchors& anchors) {
  UnknownIndex u;
  for (const auto& [id, fixed] : graph.vertices) u.index[id] = anchors.count(id) ? -1 : u.count++;
  return u;
}

Values chordal3(const Graph& graph, const Values& anchor_values) {
  const auto anchors = anchorsOf<Pose3>(graph, anchor_values.poses3);
  spanningTree<Pose3>(graph, graph.edges3, anchor_values.poses3);  // connectivity check, clear message
  const UnknownIndex u = unknownIndex(graph, anchors);
  const Eigen::MatrixXd none;
  std::vector<SeSyncWeights> weights;
  for (const Edge3& e : graph.edges3) weights.push_back(seSyncWeights(nearestPositiveDefinite<6>(e.information)));

  // Rotations, one row of R per right-hand side: x_j = R_ij^T x_i with x_v = R_v(r, :)^T.
  LinearBlockSystem rotations(3, 3, u.count);
  for (std::size_t k = 0; k < graph.edges3.size(); ++k) {
    const Edge3& e = graph.edges3[k];
    const int i = u.index.at(e.from), j = u.index.at(e.to);
    if (i < 0 && j < 0) continue;
    const Eigen::MatrixXd M = e.measurement.linear().transpose();
    const Eigen::MatrixXd xi = i < 0 ? Eigen::MatrixXd(anchors.at(e.from).linear().transpose()) : none;
    const Eigen::MatrixXd xj = j < 0 ? Eigen::MatrixXd(anchors.at(e.to).linear().transpose()) : none;
    rotations.add(i, j, M, Eigen::MatrixXd::Zero(3, 3), weights[k].kappa, xi, xj);
  }
  const Eigen::MatrixXd X = rotations.solve("rotation");
  std::unordered_map<VertexId, Eigen::Matrix3d> R;
  for (const auto& [id, fixed] : graph.vertices) {
    const int k = u.index.at(id);
    R[id] = k < 0 ? Eigen::Matrix3d(anchors.at(id).linear())
                  : geometry::nearestRotation(X.middleRows(3 * k, 3).transpose());
  }

  // Translations with the rotations fixed: t_j - t_i = R_i t_ij (weight tau), 3 right-hand sides
  // as one row: the unknown block is t_v^T (1 x 3).
  LinearBlockSystem translations(1, 3, u.count);
  const Eigen::MatrixXd one = Eigen::MatrixXd::Identity(1, 1);
  for (std::size_t k = 0; k < graph.edges3.size(); ++k) {
    const Edge3& e = graph.edges3[k];
    const int i = u.index.at(e.from), j = u.index.at(e.to);
    if (i < 0 && j < 0) continue;
    const Eigen::MatrixXd c = (R.at(e.from) * e.measurement.translation()).transpose();
    const Eigen::MatrixXd ti = i < 0 ? Eigen::MatrixXd(anchors.at(e.from).translation().transpose()) : none;
    const Eigen::MatrixXd tj = j < 0 ? Eigen::MatrixXd(anchors.at(e.to).translation().transpose()) : none;
    translations.add(i, j, one, c, weights[k].tau, ti, tj);
  }
  const Eigen::MatrixXd T = translations.solve("translation");
  Values values;
  for (const auto& [id, fixed] : graph.vertices) {
    const int k = u.index.at(id);
    values.poses3[id] = k < 0 ? anchors.at(id) : geometry::makePose(R.at(id), T.row(k).transpose());
  }
  return values;
}

Values chordal2(const Graph& graph, const Values& anchor_values) {
  const auto anchors = anchorsOf<Pose2>(graph, anchor_values.poses2);
  spanningTree<Pose2>(graph, graph.edges2, anchor_values.poses2);
  const UnknownIndex u = unknownIndex(graph, anchors);
  const Eigen::MatrixXd none;
  const auto unit = [](double theta) { return Eigen::MatrixXd(Eigen::Vector2d(std::cos(theta), std::sin(theta))); };
  std::vector<SeSyncWeights> weights;
  for (const Edge2& e : graph.edges2) weights.push_back(seSyncWeights(nearestPositiveDefinite<3>(e.information)));

  // Rotations as unit complex numbers z = (cos, sin): z_j = z_ij z_i is linear in z.
  LinearBlockSystem rotations(2, 1, u.count);
  for (std::size_t k = 0; k < graph.edges2.size(); ++k) {
    const Edge2& e = graph.edges2[k];
    const int i = u.index.at(e.from), j = u.index.at(e.to);
    if (i < 0 && j < 0) continue;
    const double c = std::cos(e.measurement.theta), s = std::sin(e.measurement.theta);
    Eigen::MatrixXd M(2, 2);
    M << c, -s, s, c;
    rotations.add(i, j, M, Eigen::MatrixXd::Zero(2, 1), weights[k].kappa, i < 0 ? unit(anchors.at(e.from).theta) : none,
                  j < 0 ? unit(anchors.at(e.to).theta) : none);
  }
  const Eigen::MatrixXd Z = rotations.solve("rotation");
  std::unordered_map<VertexId, double> theta;
  for (const auto& [id, fixed] : graph.vertices) {
    const int k = u.index.at(id);
    theta[id] = k < 0 ? anchors.at(id).theta : std::atan2(Z(2 * k + 1, 0), Z(2 * k, 0));
  }

  LinearBlockSystem translations(1, 2, u.count);
  const Eigen::MatrixXd one = Eigen::MatrixXd::Identity(1, 1);
  for (std::size_t k = 0; k < graph.edges2.size(); ++k) {
    const Edge2& e = graph.edges2[k];
    const int i = u.index.at(e.from), j = u.index.at(e.to);
    if (i < 0 && j < 0) continue;
    const double ci = std::cos(theta.at(e.from)), si = std::sin(theta.at(e.from));
    Eigen::MatrixXd c(1, 2);
    c << ci * e.measurement.x - si * e.measurement.y, si * e.measurement.x + ci * e.measurement.y;
    Eigen::MatrixXd ti, tj;
    if (i < 0) {
      ti.resize(1, 2);
      ti << anchors.at(e.from).x, anchors.at(e.from).y;
    }
    if (j < 0) {
      tj.resize(1, 2);
      tj << anchors.at(e.to).x, anchors.at(e.to).y;
    }
    translations.add(i, j, one, c, weights[k].tau, ti, tj);
  }
  const Eigen::MatrixXd T = translations.solve("translation");
  Values values;
  for (const auto& [id, fixed] : graph.vertices) {
    const int k = u.index.at(id);
    values.poses2[id] = k < 0 ? anchors.at(id) : Pose2(T(k, 0), T(k, 1), theta.at(id));
  }
  return values;
}

}  // namespace

Values odometryInitialization(const Graph& graph, const Values& anchor_values) {
  Values values;
  if (graph.dimension == 3) {
    for (const auto& [id, pose] : spanningTree<Pose3>(graph, graph.edges3, anchor_values.poses3)) values.poses3.emplace(id, pose);
  } else {
    for (const auto& [id, pose] : spanningTree<Pose2>(graph, graph.edges2, anchor_values.poses2)) values.poses2.emplace(id, pose);
  }
  return values;
}

Values chordalInitialization(const Graph& graph, const Values& anchor_values) {
  if (graph.vertices.empty()) return {};
  return graph.dimension == 3 ? chordal3(graph, anchor_values) : chordal2(graph, anchor_values);
}

Values initialValues(const Graph& graph, const Values& file_values, Initialization init) {
  switch (init) {
    case Initialization::Odometry: return odometryInitialization(graph, file_values);
    case Initialization::Chordal: return chordalInitialization(graph, file_values);
    case Initialization::File: break;
  }
  for (const auto& [id, fixed] : graph.vertices) {
    const bool has = graph.dimension == 3 ? file_values.poses3.count(id) > 0 : file_values.poses2.count(id) > 0;
    if (!has) {
      throw std::invalid_argument("vertex " + std::to_string(id) +
                                  " has no initial pose (no VERTEX line); use the odometry or chordal initialization");
    }
  }
  return file_values;
}

}  // namespace mapstation::posegraph
