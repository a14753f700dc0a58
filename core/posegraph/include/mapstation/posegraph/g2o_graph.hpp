#pragma once
// Between core/io's PoseGraphFile (g2o / TORO) and Graph + Values. FIX lines become fixed
// vertices; vertices without a VERTEX line (files with edges only) are absent from the Values.
#include "mapstation/io/posegraph_io.hpp"
#include "mapstation/posegraph/graph.hpp"

namespace mapstation::posegraph {

struct GraphFromFile {
  Graph graph;
  Values values;  // the VERTEX lines
  std::size_t vertices_without_guess = 0;  // edge ends with no VERTEX line
};

GraphFromFile graphFromFile(const io::PoseGraphFile& file);
// `file` with its VERTEX lines replaced by `values` (in id order), edges and FIX kept as they are.
io::PoseGraphFile withVertices(const io::PoseGraphFile& file, const Values& values);

}  // namespace mapstation::posegraph
