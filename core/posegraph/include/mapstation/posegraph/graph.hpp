#pragma once
// The pose graph (GTSAM-like): vertices, relative-pose edges, priors and fixed flags, kept apart
// from the estimate (Values, poses by id). The optimizer never changes a Graph; it returns new
// Values. Edge convention (g2o's and the seed's eq. 5-6): the measurement Z is the pose of `to` in
// the frame of `from`, and the error is that of E = Z^-1 * T_from^-1 * T_to (see residuals.hpp).
#include <Eigen/Core>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "mapstation/geometry/robust_kernel.hpp"
#include "mapstation/geometry/se2.hpp"
#include "mapstation/geometry/se3.hpp"

namespace mapstation::posegraph {

using geometry::Matrix6d;
using geometry::Pose2;
using geometry::Pose3;
using VertexId = long;

// The kernels are geometry's (robust_kernel.hpp there, g2o's convention without the 1/2), on the
// squared Mahalanobis norm s = e' Omega e:
//   none:   rho = s
//   huber:  rho = s for s <= d^2, else 2 d sqrt(s) - d^2
//   cauchy: rho = d^2 log(1 + s / d^2)
// with d = scale, in units of the whitened residual (so d ~ a few sigmas).
using geometry::RobustKernelType;
using geometry::robustKernelName;  // "none", "huber", "cauchy"
// The kernels the pose graph offers: none, huber, cauchy.
std::optional<RobustKernelType> robustKernelFromName(const std::string& name);

struct RobustKernel {
  RobustKernelType type = RobustKernelType::None;
  double scale = 1.0;
  double rho(double s) const;
  double weight(double s) const;  // rho'(s), the IRLS weight
};

struct Edge3 {
  VertexId from = 0, to = 0;
  Pose3 measurement = Pose3::Identity();                 // T_from_to
  Matrix6d information = Matrix6d::Identity();           // over g2o's error (x, y, z, qx, qy, qz)
  std::optional<RobustKernel> kernel;                     // overrides the run's kernel
  std::string kind;                                       // e.g. "odometry", "loop" (free text)
};

struct Edge2 {
  VertexId from = 0, to = 0;
  Pose2 measurement;
  Eigen::Matrix3d information = Eigen::Matrix3d::Identity();  // over (x, y, theta)
  std::optional<RobustKernel> kernel;
  std::string kind;
};

// A prior on one pose: the error of Z^-1 * T_id, weighted like an edge.
struct Prior3 { VertexId id = 0; Pose3 measurement = Pose3::Identity(); Matrix6d information = Matrix6d::Identity(); };
struct Prior2 { VertexId id = 0; Pose2 measurement; Eigen::Matrix3d information = Eigen::Matrix3d::Identity(); };

struct Graph {
  int dimension = 3;  // 3: SE(3) vertices; 2: SE(2)
  // Vertex ids; edge ends are added by addEdge. Kept sorted (std::map) so runs are reproducible.
  std::map<VertexId, bool> vertices;  // id -> fixed
  std::vector<Edge3> edges3;
  std::vector<Edge2> edges2;
  std::vector<Prior3> priors3;
  std::vector<Prior2> priors2;

  void addVertex(VertexId id, bool fixed = false);
  void setFixed(VertexId id, bool fixed = true);
  void addEdge(Edge3 edge);  // adds both ends as vertices when new
  void addEdge(Edge2 edge);
  std::size_t edgeCount() const { return dimension == 3 ? edges3.size() : edges2.size(); }
  std::size_t fixedCount() const;
  bool isFixed(VertexId id) const;
};

// The estimate: poses by id (poses3 for SE(3) graphs, poses2 for SE(2)).
struct Values {
  std::map<VertexId, Pose3> poses3;
  std::map<VertexId, Pose2> poses2;
  std::size_t size() const { return poses3.size() + poses2.size(); }
};

}  // namespace mapstation::posegraph
