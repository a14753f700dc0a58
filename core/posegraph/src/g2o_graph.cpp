#include "mapstation/posegraph/g2o_graph.hpp"

#include <set>

namespace mapstation::posegraph {

GraphFromFile graphFromFile(const io::PoseGraphFile& file) {
  GraphFromFile out;
  Graph& g = out.graph;
  g.dimension = file.dimension == 2 ? 2 : 3;
  if (g.dimension == 3) {
    for (const io::Vertex3& v : file.vertices3) {
      g.addVertex(v.id);
      out.values.poses3[v.id] = v.pose;
    }
    for (const io::Edge3& e : file.edges3) g.addEdge(Edge3{e.from, e.to, e.measurement, e.information, std::nullopt, ""});
  } else {
    for (const io::Vertex2& v : file.vertices2) {
      g.addVertex(v.id);
      out.values.poses2[v.id] = v.pose;
    }
    for (const io::Edge2& e : file.edges2) g.addEdge(Edge2{e.from, e.to, e.measurement, e.information, std::nullopt, ""});
  }
  for (long id : file.fixed) g.setFixed(id, true);
  out.vertices_without_guess = g.vertices.size() - out.values.size();
  return out;
}

io::PoseGraphFile withVertices(const io::PoseGraphFile& file, const Values& values) {
  io::PoseGraphFile out = file;
  out.vertices2.clear();
  out.vertices3.clear();
  if (file.dimension == 2) {
    out.dimension = 2;
    for (const auto& [id, pose] : values.poses2) out.vertices2.push_back({id, pose});
  } else {
    out.dimension = 3;
    for (const auto& [id, pose] : values.poses3) out.vertices3.push_back({id, pose});
  }
  return out;
}

}  // namespace mapstation::posegraph
