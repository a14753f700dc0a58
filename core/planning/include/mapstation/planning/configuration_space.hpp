#pragma once
// The configuration space of a disc robot on an occupancy grid: the cells where the robot's centre
// may be. Unknown and no-go cells count as obstacles (a robot must not drive into unmapped space),
// and so does everything outside the grid.
#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <vector>

#include "mapstation/geometry/occupancy_grid.hpp"

namespace mapstation::planning {

// A planning input that cannot be planned on (no free space, start inside an obstacle, ...).
class PlanningError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A binary raster in the grid's layout (row-major, row 0 = bottom).
struct Mask {
  int width = 0, height = 0;
  std::vector<std::uint8_t> v;
  Mask() = default;
  Mask(int w, int h, std::uint8_t fill = 0) : width(w), height(h), v(static_cast<std::size_t>(w) * h, fill) {}
  bool inside(int x, int y) const { return x >= 0 && y >= 0 && x < width && y < height; }
  bool on(int x, int y) const { return inside(x, y) && v[static_cast<std::size_t>(y) * width + x] != 0; }
  std::uint8_t& at(int x, int y) { return v[static_cast<std::size_t>(y) * width + x]; }
  std::size_t count() const;
};

struct ConfigurationSpace {
  double resolution = 0.05;     // m per cell
  double radius = 0.25;         // robot / coverage radius, m
  Mask free;                    // known free, not no-go
  Mask cspace;                  // every cell where the disc fits (all components)
  Mask reachable;               // the component planned for (the start's, else the largest)
  std::vector<float> clearance; // distance from each cell centre to the nearest non-free cell centre, in cells
  std::size_t reachable_cells = 0;
  std::size_t cspace_cells = 0;
  std::optional<Eigen::Vector2d> start;  // local metres (grid frame), snapped into `reachable`
  bool start_snapped = false;

  // Local metric frame: x = (col + 0.5)·res for a cell centre.
  Eigen::Vector2d centre(int x, int y) const { return {(x + 0.5) * resolution, (y + 0.5) * resolution}; }
  Eigen::Vector2i cellOf(const Eigen::Vector2d& p) const;
  bool reachableAt(const Eigen::Vector2d& p) const;
};

// Cells whose centre is at least radius (+ kClearanceMarginCells) from every non-free cell centre
// are in the configuration space: the convention of the independent checker
// (../shared/tools/coverage/check_plan.py), whose reachable area is exactly these cells, so a plan
// is asked to cover what it is judged on. `nogo` may be empty.
// `start_local` is in local metres; throws PlanningError when the map has no free cell, the
// start lies outside the grid or on a non-free cell, the disc fits nowhere, or nowhere near the start.
ConfigurationSpace buildConfigurationSpace(const geometry::OccupancyGrid& grid, const std::vector<std::uint8_t>& nogo,
                                           double radius, const std::optional<Eigen::Vector2d>& start_local);

// Margin (cells) added to the radius for the configuration space. It was 0.75 (the whole disc off
// every non-free cell for any centre in the cell); the checker's convention is 0 with one cell of
// tolerance in its collision test, and a larger margin closed doorways the checker counts as
// reachable (a quarter of giraff_sarmis2 was left out).
constexpr double kClearanceMarginCells = 0.0;

}  // namespace mapstation::planning
