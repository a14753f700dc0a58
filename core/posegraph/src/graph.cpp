#include "mapstation/posegraph/graph.hpp"

#include <algorithm>
#include <cmath>

namespace mapstation::posegraph {

const char* robustKernelName(RobustKernelType type) {
  switch (type) {
    case RobustKernelType::None: return "none";
    case RobustKernelType::Huber: return "huber";
    case RobustKernelType::Cauchy: return "cauchy";
  }
  return "none";
}

std::optional<RobustKernelType> robustKernelFromName(const std::string& name) {
  if (name == "none") return RobustKernelType::None;
  if (name == "huber") return RobustKernelType::Huber;
  if (name == "cauchy") return RobustKernelType::Cauchy;
  return std::nullopt;
}

double RobustKernel::rho(double s) const {
  const double d2 = scale * scale;
  switch (type) {
    case RobustKernelType::None: return s;
    case RobustKernelType::Huber: return s <= d2 ? s : 2.0 * scale * std::sqrt(s) - d2;
    case RobustKernelType::Cauchy: return d2 * std::log1p(s / d2);
  }
  return s;
}

double RobustKernel::weight(double s) const {
  const double d2 = scale * scale;
  switch (type) {
    case RobustKernelType::None: return 1.0;
    case RobustKernelType::Huber: return s <= d2 ? 1.0 : scale / std::sqrt(s);
    case RobustKernelType::Cauchy: return 1.0 / (1.0 + s / d2);
  }
  return 1.0;
}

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
