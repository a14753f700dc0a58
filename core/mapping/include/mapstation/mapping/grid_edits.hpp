#pragma once
// The operator's edits of a grid map, shared by the GUI and the tests. Each takes the current
// layers and returns the diff it would make (nothing is changed here); the session's grid edit
// Command (session/grid_commands.hpp) applies it and keeps it for undo. Shapes are in map coordinates (metres, the grid's frame incl. its
// origin yaw); a cell is inside a shape when its centre is.
#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "mapstation/mapping/grid_diff.hpp"

namespace mapstation::mapping {

using Polygon2 = std::vector<Eigen::Vector2d>;

// Brush: the disc of `radius` metres around `center` (at least the cell under the centre).
GridDiff paintDisc(const GridLayers& layers, const Eigen::Vector2d& center, double radius, geometry::Occupancy value);
// A brush stroke: discs along the polyline, as one edit (one undo).
GridDiff paintStroke(const GridLayers& layers, const Polygon2& path, double radius, geometry::Occupancy value);
// The axis-aligned (in the map frame) rectangle spanned by two corners.
GridDiff fillRectangle(const GridLayers& layers, const Eigen::Vector2d& corner_a, const Eigen::Vector2d& corner_b,
                       geometry::Occupancy value);
// Even-odd rule; at least 3 vertices (fewer change nothing).
GridDiff fillPolygon(const GridLayers& layers, const Polygon2& polygon, geometry::Occupancy value);

// No-go layer: `nogo` true paints no-go, false erases it.
GridDiff paintNoGoDisc(const GridLayers& layers, const Eigen::Vector2d& center, double radius, bool nogo);
GridDiff fillNoGoPolygon(const GridLayers& layers, const Polygon2& polygon, bool nogo);

// Morphological opening / closing of the occupied cells with a (2r+1) x (2r+1) square:
// opening removes obstacles thinner than 2r+1 cells (the removed cells become free); closing
// fills gaps between obstacles narrower than that (the filled cells become occupied). Opening
// also removes thin walls: the GUI shows the diff before the operator keeps it.
GridDiff openObstacles(const GridLayers& layers, int radius_cells);
GridDiff closeObstacles(const GridLayers& layers, int radius_cells);

// Specks: 8-connected groups of at most `max_cells` occupied or unknown cells whose every
// neighbour is free become free (sensor noise, a person walking by, a missed floor patch).
// Unlike opening, it never touches a wall, however thin, because walls are not islands.
GridDiff removeSpecks(const GridLayers& layers, int max_cells);

// Keeps one 4-connected free region (the largest, or the one holding `keep_point`); every
// other free cell becomes unknown: unreachable free space (behind glass, outside a window)
// must not be planned into.
GridDiff keepLargestFreeRegion(const GridLayers& layers, const std::optional<Eigen::Vector2d>& keep_point = {});

// The restore eraser: the cells of a brush stroke (as paintStroke picks them) set back to their
// value in `base` (same size as the layers' grid, else nothing changes).
GridDiff restoreStroke(const GridLayers& layers, const geometry::OccupancyGrid& base, const Polygon2& path, double radius);

// Every cell and mask cell that differs from `from` to `to` (same size, else std::invalid_argument);
// an empty mask counts as all allowed.
GridDiff diffLayers(const GridLayers& from, const GridLayers& to, std::string label);

// Map coordinates of a cell centre and the cell holding a point (may be outside the grid).
Eigen::Vector2d cellCenter(const geometry::OccupancyGrid& grid, int x, int y);
Eigen::Vector2i cellOf(const geometry::OccupancyGrid& grid, const Eigen::Vector2d& point);

}  // namespace mapstation::mapping
