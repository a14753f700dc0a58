#pragma once
// The Ceres 2.1 peer of the benchmark: the same graph, the same start, the same g2o-convention
// residual (our own cost functors, autodiff), LM with SPARSE_NORMAL_CHOLESKY on SuiteSparse.
// Linked into posegraph_bench only.
#include "mapstation/posegraph/graph.hpp"

namespace mapstation::posegraph::bench {

struct CeresRun {
  Values values;
  double seconds = 0.0;        // ceres::Solve total time
  int iterations = 0;
  std::string termination;     // Ceres' termination type and message
  int threads_used = 0;
};

CeresRun solveWithCeres(const Graph& graph, const Values& initial, int max_iterations, double function_tolerance,
                        int threads);

}  // namespace mapstation::posegraph::bench
