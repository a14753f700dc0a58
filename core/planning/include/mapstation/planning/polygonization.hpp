#pragma once
// Polygons with holes of a free region (OpenCV contours), simplified so that the 1-cell staircases
// of rectilinear real maps (and of walls a little off the grid axes) become straight edges instead
// of a saw-tooth of critical points for the decomposition.
#include <Eigen/Core>
#include <vector>

#include "mapstation/planning/configuration_space.hpp"

namespace mapstation::planning {

struct PolygonWithHoles {
  std::vector<Eigen::Vector2d> outer;               // cell-centre coordinates (cells, not metres)
  std::vector<std::vector<Eigen::Vector2d>> holes;
};

struct Polygonization {
  std::vector<PolygonWithHoles> polygons;
  Mask simplified;  // the simplified polygons rasterized again (holes cut out)
  std::size_t vertices = 0;
};

// `tolerance_cells` is the Douglas-Peucker tolerance; 1.5 cells removes 1-cell staircases.
// Without `rasterize` the simplified mask is left empty (the outlines alone, for their directions).
Polygonization polygonize(const Mask& region, double tolerance_cells = 1.5, bool rasterize = true);

// `shape` with its small holes filled: every 4-connected part outside the shape that does not
// touch the grid border and has at most `max_cells` cells. A small obstacle then no longer makes
// critical points for the decomposition: the lanes through it are cut into runs (driven around
// it), instead of the cell being cut into four. Returns the number of holes filled.
std::size_t fillSmallHoles(Mask& shape, std::size_t max_cells);

// Dominant edge directions (radians in [0, π)) of the polygons, strongest first: a length-weighted
// histogram of edge angles (1° bins, smoothed), peaks at least 10° apart; the perpendicular of the
// strongest is always included. At most `max_directions`.
std::vector<double> dominantDirections(const Polygonization& polygons, int max_directions = 4);

}  // namespace mapstation::planning
