#pragma once
// Evaluating an estimate, independent of any solver (the benchmark scores Ceres with these too).
//  - g2o's chi2: sum over edges (and priors) of e' Omega e with g2o's error (residuals.hpp).
//  - SE-Sync's objective f (Rosen et al., IJRR 2019, eq. 10, no 1/2):
//      f = sum kappa ||R_j - R_i R_ij||_F^2 + tau ||t_j - t_i - R_i t_ij||^2,
//    2D: tau = 2 / tr(Sigma_t), kappa = Omega_theta; 3D: tau = 3 / tr(Sigma_t),
//    kappa = 3 / (2 tr(Sigma_R)), Sigma = inverse of the translation / rotation diagonal block
//    of the information (as SE-Sync reads g2o files). Priors are not part of f.
#include <vector>

#include "mapstation/posegraph/graph.hpp"

namespace mapstation::posegraph {

double g2oChi2(const Graph& graph, const Values& values);
// Per edge (index of edges3 / edges2), without priors.
std::vector<double> edgeChi2(const Graph& graph, const Values& values);
double seSyncObjective(const Graph& graph, const Values& values);

// SE-Sync's scalar weights of one edge.
struct SeSyncWeights { double kappa = 0.0, tau = 0.0; };
SeSyncWeights seSyncWeights(const Matrix6d& information);
SeSyncWeights seSyncWeights(const Eigen::Matrix3d& information);

}  // namespace mapstation::posegraph
