#pragma once
// Synthetic pose graphs with ground truth for the posegraph tests: a helix driven three times
// around (odometry edges plus loop closures between laps), with Gaussian noise and optionally a
// share of the loop closures replaced by gross outliers.
#include <random>
#include <vector>

#include "mapstation/posegraph/graph.hpp"

namespace mapstation::posegraph::test {

struct SyntheticGraph {
  Graph graph;
  Values truth;
  Values odometry;  // odometry chain from the noisy measurements
  std::vector<std::size_t> outlier_edges;  // indices into graph.edges3 / edges2
};

// laps x per_lap poses on a circle of radius 10 m (3D: rising 0.5 m per lap, with roll/pitch
// wiggles). Loop closures join pose k with k + per_lap. outlier_ratio of the loop closures get a
// measurement off by metres and tens of degrees.
SyntheticGraph makeLoopGraph(int dimension, int laps, int per_lap, double sigma_t, double sigma_r,
                             double outlier_ratio, unsigned seed);

// Translation RMSE between two value sets over the vertices of `truth` (the first pose is fixed
// at the truth, so no alignment is needed).
double translationRmse(const Values& truth, const Values& estimate);

}  // namespace mapstation::posegraph::test
