#pragma once
// Independent checks of a path: the area its coverage disc sweeps (rasterized: a cell counts when
// its centre comes within the radius of the path) and collisions (a point of the path whose disc
// may reach the centre of a non-free cell, by the clearance field).
#include <Eigen/Core>
#include <vector>

#include "mapstation/planning/configuration_space.hpp"

namespace mapstation::planning {

// Marks the cells swept by a disc moving along a polyline (local metres); returns how many cells
// of `count_in` turned from unmarked to marked.
class SweptDisc {
 public:
  SweptDisc(int width, int height, double resolution, double radius);
  std::size_t addSegment(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Mask& count_in);
  std::size_t addPath(const std::vector<Eigen::Vector2d>& path, const Mask& count_in);
  const Mask& covered() const { return covered_; }

 private:
  std::size_t stamp(const Eigen::Vector2d& p_cells, const Mask& count_in);
  Mask covered_;
  Mask stamped_;  // cells already stamped as a disc centre
  double res_, r_cells_;
  int reach_ = 0;
  std::vector<int> half_width_;  // per row dy of the disc, the largest |dx| in it (-1: none)
};

struct PathCheck {
  std::size_t reachable_cells = 0, covered_cells = 0;
  double covered_fraction = 0.0;    // of the reachable configuration space
  double covered_area_m2 = 0.0;
  std::size_t collisions = 0;       // path segments with a point in collision
  double min_clearance_m = 0.0;     // smallest distance from the cell of a path sample to a non-free cell centre
};

// A point this close to a grid line (in cells) may fall in either cell once the written path is
// rounded (the CSV keeps 0.1 mm; the checker floors the rounded value). 0.02 cells is 1 mm at 5 cm.
constexpr double kBoundaryToleranceCells = 0.02;

// Collisions count every cell a sample within kBoundaryToleranceCells of a grid line could fall in,
// so a vertex on a cell corner next to an obstacle is a collision here as it is for the checker.
// `covered` (optional) receives the cells the path covers (SweptDisc::covered).
PathCheck checkPath(const ConfigurationSpace& cs, const std::vector<Eigen::Vector2d>& path, Mask* covered = nullptr);

// Repairs vertices (local metres) that lie within kBoundaryToleranceCells of a grid line where a
// cell they could be rounded into is too close to an obstacle (the checker's collision): each
// moves 1.5 times that distance inside the cell it is in (by floor, as every internal check sees
// it), at most 0.03 cells, so rounding cannot carry it over. Other vertices are left alone (a
// nudge on the short chords of a rounded turn would make a sharp turn). Vertices before `first`
// (a start the user gave) are kept. Returns how many moved.
std::size_t moveOffCellBoundaries(std::vector<Eigen::Vector2d>& path, const ConfigurationSpace& cs,
                                  std::size_t first = 0);

}  // namespace mapstation::planning
