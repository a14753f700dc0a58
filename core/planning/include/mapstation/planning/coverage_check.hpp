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
  double res_, r_cells_;
};

struct PathCheck {
  std::size_t reachable_cells = 0, covered_cells = 0;
  double covered_fraction = 0.0;    // of the reachable configuration space
  double covered_area_m2 = 0.0;
  std::size_t collisions = 0;       // path segments with a point in collision
  double min_clearance_m = 0.0;     // smallest distance from the cell of a path sample to a non-free cell centre
};

PathCheck checkPath(const ConfigurationSpace& cs, const std::vector<Eigen::Vector2d>& path);

}  // namespace mapstation::planning
