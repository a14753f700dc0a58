#include "mapstation/gui/scene.hpp"

#include <algorithm>

namespace mapstation::gui {

const char* pointColoringName(PointColoring coloring) {
  switch (coloring) {
    case PointColoring::Height: return "height";
    case PointColoring::Intensity: return "intensity";
    case PointColoring::Scan: return "scan";
    case PointColoring::Correction: return "correction";
  }
  return "height";
}

std::size_t Scene::totalPoints() const {
  std::size_t n = 0;
  for (const auto& layer : points) n += layer.points ? layer.points->size() : 0;
  return n;
}

Eigen::AlignedBox3f Scene::bounds() const {
  Eigen::AlignedBox3f box;
  for (const auto& layer : points) {
    if (!layer.points || layer.points->empty()) continue;
    // The points are shuffled, so a strided sample of a few hundred is representative.
    const std::size_t step = std::max<std::size_t>(1, layer.points->size() / 256);
    for (std::size_t i = 0; i < layer.points->size(); i += step) {
      const Eigen::Vector4f& p = (*layer.points)[i];
      box.extend((layer.model * Eigen::Vector4f(p.x(), p.y(), p.z(), 1.f)).head<3>());
    }
  }
  for (const auto& layer : lines) {
    for (const auto& v : layer.vertices) box.extend(v.position);
  }
  if (grid && grid->width > 0) {
    box.extend(Eigen::Vector3f(grid->origin_x, grid->origin_y, grid->z));
    box.extend(Eigen::Vector3f(grid->origin_x + grid->width * grid->resolution,
                               grid->origin_y + grid->height * grid->resolution, grid->z));
  }
  return box;
}

}  // namespace mapstation::gui
