#pragma once
// Levenberg-Marquardt on a pose graph: optimize(graph, initial) returns new Values and a Summary.
// The cost is g2o's chi2 (sum e' Omega e, see residuals.hpp) under the robust kernels. Gauge:
// fixed vertices and priors; unanchored components get their first vertex fixed.
// Trust region schedule (Nielsen): a step that lowers the cost is kept and lambda shrinks by
// max(1/3, 1 - (2 rho - 1)^3); a step that does not is undone and lambda grows (x2, x4, ...).
#include "mapstation/common/progress.hpp"
#include "mapstation/posegraph/graph.hpp"
#include "mapstation/posegraph/options.hpp"
#include "mapstation/posegraph/summary.hpp"

namespace mapstation::posegraph {

struct OptimizationResult {
  Values values;
  Summary summary;
};

// `progress` (optional) gets every iteration as a common::Iteration (solver "posegraph", cost =
// the robust cost, step_size = |dx|, lambda, accepted); its answer Abort ends the run with
// UserAbort (the values are the last accepted ones), TerminateSuccessfully with UserSuccess. The
// default Progress::iteration aborts when cancelled().
// Throws std::invalid_argument for invalid options, a Values missing a vertex of the graph,
// edges naming themselves (from == to), non-finite measurements or information.
OptimizationResult optimize(const Graph& graph, const Values& initial, const OptimizerOptions& options = {},
                            common::Progress* progress = nullptr);

}  // namespace mapstation::posegraph
