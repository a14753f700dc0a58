#include "mapstation/posegraph/graph.hpp"

#include <algorithm>
#include <cmath>

namespace mapstation::posegraph {

std::optional<RobustKernelType> robustKernelFromName(const std::string& name) {
  const auto type = geometry::robustKernelFromName(name);
  if (type == RobustKernelType::None || type == RobustKernelType::Huber || type == RobustKernelType::Cauchy) return type;
  return std::nullopt;
}

double RobustKernel::rho(double s) const { return geometry::robustRho(type, scale, s); }

double RobustKernel::weight(double s) const { return geometry::robustWeight(type, scale, s); }

void Graph::addVertex(VertexId id, bool fixed) {
  auto [it, inserted] = vertices.emplace(id, fixed);
  if (!inserted && fixed) it->second = true;
}

void Graph::setFixed(VertexId id, bool fixed) { vertices[id] = fixed; }

void Graph::addEdge(Edge3 edge) {
  addVertex(edge.from);
  addVertex(edge.to);
  edges3.push_back(std::move(edge));
}

void Graph::addEdge(Edge2 edge) {
  addVertex(edge.from);
  addVertex(edge.to);
  edges2.push_back(std::move(edge));
}

std::size_t Graph::fixedCount() const {
  return static_cast<std::size_t>(std::count_if(vertices.begin(), vertices.end(), [](const auto& v) { return v.second; }));
}

bool Graph::isFixed(VertexId id) const {
  const auto it = vertices.find(id);
  return it != vertices.end() && it->second;
}

}  // namespace mapstation::posegraph
