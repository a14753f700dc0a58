#pragma once
// Initial guesses for a pose graph (Values for every vertex of the graph).
//  - odometryInitialization: composes the i -> i+1 edges from the anchor (the first fixed vertex,
//    else the lowest id, at its pose in `anchor_values` or the identity); vertices the chain does
//    not reach are filled through a breadth-first spanning tree over all edges.
//  - chordalInitialization (Carlone et al., "Initialization techniques for 3D SLAM", ICRA 2015;
//    Martinec & Pajdla 2007): the rotations from the linear least squares R_j = R_i R_ij over all
//    edges (weighted by SE-Sync's kappa) with the anchor's rotation known, each projected to SO(d)
//    by SVD; then, with the rotations fixed, the translations from the linear least squares
//    t_j - t_i = R_i t_ij (weighted by tau). Both are sparse Cholesky solves; the rotation
//    system is the same for the d rows of R, so it is factored once.
// Both throw std::invalid_argument when a vertex cannot be reached from the anchor (disconnected).
#include "mapstation/posegraph/graph.hpp"
#include "mapstation/posegraph/options.hpp"

namespace mapstation::posegraph {

Values odometryInitialization(const Graph& graph, const Values& anchor_values = {});
Values chordalInitialization(const Graph& graph, const Values& anchor_values = {});

// The start for `init`: File returns `file_values` (std::invalid_argument naming the first
// vertex without a pose, e.g. for files with edges only); the others are computed, with the
// fixed vertices kept at their `file_values` poses when present.
Values initialValues(const Graph& graph, const Values& file_values, Initialization init);

}  // namespace mapstation::posegraph
