#pragma once
// The pose graph as a least-squares problem for the LM loop: SE(3) vertices in one of the three
// parameterizations, or SE(2) vertices. Factors are edges and priors with their information
// already checked (positive definite) and their kernel resolved.
#include <memory>
#include <utility>
#include <vector>

#include "levenberg_marquardt.hpp"
#include "mapstation/posegraph/graph.hpp"
#include "mapstation/posegraph/parameterization.hpp"

namespace mapstation::posegraph::detail {

template <int D>
struct Factor {
  int vi = -1, vj = -1;  // vertex positions; vi = -1 for a prior (T_i = identity)
  int fi = -1, fj = -1;  // free indices, -1 for fixed vertices (and the prior's missing end)
  Eigen::Matrix<double, D, D> omega = Eigen::Matrix<double, D, D>::Identity();
  RobustKernel kernel;
};
struct Factor3 : Factor<6> { Pose3 Z_inv = Pose3::Identity(); };
struct Factor2 : Factor<3> { Pose2 Z_inv; };

// Free vertex index per vertex position (-1 when fixed), shared by both problems.
struct VertexLayout {
  std::vector<VertexId> ids;  // by position
  std::vector<int> free_index;
  int free_count = 0;
};

std::unique_ptr<LeastSquaresProblem> makeProblemSE3(const VertexLayout& layout, std::vector<Factor3> factors,
                                                    std::vector<Pose3> poses, Parameterization p);
std::unique_ptr<LeastSquaresProblem> makeProblemSE2(const VertexLayout& layout, std::vector<Factor2> factors,
                                                    std::vector<Pose2> poses);
// The poses after optimization (by position).
std::vector<Pose3> posesSE3(const LeastSquaresProblem& problem);
std::vector<Pose2> posesSE2(const LeastSquaresProblem& problem);

template <class F>
std::vector<std::pair<int, int>> factorEnds(const std::vector<F>& factors) {
  std::vector<std::pair<int, int>> ends;
  ends.reserve(factors.size());
  for (const auto& f : factors) ends.emplace_back(f.fi, f.fj);
  return ends;
}

}  // namespace mapstation::posegraph::detail
