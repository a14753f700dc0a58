#pragma once
// Boustrophedon cellular decomposition (Choset) of a free region on a grid, for one sweep
// direction: the region is rotated so that the lanes run along the image columns, and a sweep
// line moves column by column. Each column meets the region in intervals; a cell continues while
// an interval overlaps exactly one interval of the previous column and vice versa. Where the
// number of intervals changes (a split or merge at an obstacle: a critical point) new cells start,
// and the cells on both sides become neighbours in the Reeb graph. Every cell is monotone along
// the lane direction, so parallel lanes sweep it without leaving it.
#include <utility>
#include <vector>

#include "mapstation/planning/configuration_space.hpp"

namespace mapstation::planning {

struct Decomposition {
  double angle = 0.0;              // lane direction (radians, grid frame); the sweep line moves across it
  int cell_count = 0;
  std::vector<int> label;          // per grid cell: cell id, -1 outside the region
  std::vector<std::size_t> cell_size;          // grid cells per cell
  std::vector<std::pair<int, int>> reeb_edges; // cells adjacent at a critical point (a < b)
  int critical_points = 0;         // split/merge events seen by the sweep line
  int merged_small_cells = 0;      // cells under the minimum size merged into a neighbour
};

// `shape` is the (simplified) region that defines the cells; every cell of `region` gets the label
// of the nearest cell of `shape`. Cells smaller than `min_cell_cells` are merged into their
// largest Reeb neighbour (slivers from the map's clutter are not worth a cluster of their own).
// With `continue_cells` a cell is not ended at every critical point: at a split it continues into
// the branch it shares the most rows with, at a join into the joined interval (from the incoming
// cell it shares the most rows with). Cells stay monotone (one interval per column), so their
// sweeps are what the cells before and after would have driven, continued without a transfer.
Decomposition decompose(const Mask& shape, const Mask& region, double angle, std::size_t min_cell_cells,
                        bool continue_cells = false);

// The sweep line's view of `shape` along `angle`: per column of the rotated grid (across the lane
// direction) the intervals of samples inside the shape, the gaps of rasterized edges closed and
// slivers dropped. Both decompositions of a direction (textbook and continuing) start from it.
struct SweepColumns {
  double angle = 0.0, ca = 1.0, sa = 0.0, qminx = 0.0, qminy = 0.0;  // the rotation and its origin
  std::vector<std::vector<std::pair<int, int>>> intervals;           // per column: [lo, hi] rows
};
SweepColumns sweepColumns(const Mask& shape, double angle);
// decompose(shape, region, angle, ...) is decompose(sweepColumns(shape, angle), region, ...).
Decomposition decompose(const SweepColumns& columns, const Mask& region, std::size_t min_cell_cells,
                        bool continue_cells = false);

}  // namespace mapstation::planning
