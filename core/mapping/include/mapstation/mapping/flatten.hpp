#pragma once
// Flatten: the registered 3D scans -> a 2D occupancy grid for a ground robot.
//
// How (the why of each choice is in flatten.cpp):
//  1. Every point, placed in the world by its scan's pose (deskewed by its own time when the
//     scan has per-point times), is counted into a 3D voxel of `resolution` size; only the
//     counts and mean heights per voxel are kept, so memory grows with the mapped surface, not
//     with the number of scans.
//  2. The floor is a height field on `floor_cell` cells grown from the cells under the scan
//     origins (the robot stands on the floor): a neighbour takes the height level of its own
//     points nearest to the current cell's floor when the step is within what `max_floor_slope`
//     allows, so ramps are followed while car roofs, table tops and the landing seen from below
//     are not taken as floor. Cells the growth does not reach inherit the nearest grown height.
//  3. A cell with at least `min_obstacle_points` points between min_height and max_height above
//     its floor is occupied; otherwise it is free when its floor was seen there, or when a ray
//     from a scan origin crossed it below floor + ray_max_height (nothing stood in its way);
//     the rest is unknown.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "mapstation/geometry/occupancy_grid.hpp"
#include "mapstation/geometry/se3.hpp"

namespace mapstation::mapping {

struct FlattenOptions {
  double resolution = 0.05;  // metres per grid cell (the seed used 0.03; 0.05 halves memory and time)
  double min_height = 0.1;   // band of heights above the floor that block the robot: below
  double max_height = 1.8;   // min_height is floor (noise, markings), above max_height it drives under
  // Floor height-field cell (rounded to a whole number of grid cells): coarse enough that most
  // cells hold floor points even far from the sensor, fine enough to follow a ramp.
  double floor_cell = 0.2;
  // Steepest floor the growth follows (degrees); steeper steps (kerbs, car bodies, landings)
  // are obstacles. Parking ramps are <= 15 % (8.5 deg); 15 deg leaves room for pose tilt.
  double max_floor_slope_deg = 15.0;
  // Extra height step allowed between neighbouring floor cells on top of the slope, for range
  // noise (the simulator's 2 cm sigma gives floor levels that scatter by a few centimetres).
  double floor_step_tolerance = 0.05;
  // |height above floor| within this counts as "floor seen here".
  double floor_tolerance = 0.06;
  int min_floor_points = 2;     // points a height level needs to be a floor candidate (noise guard)
  int min_obstacle_points = 2;  // points in the band that make a cell occupied (noise guard)
  double min_range = 0.3;       // points closer to the sensor are the robot or its carrier
  double max_range = 40.0;      // farther points are dropped: sparse, and pose errors grow with range
  bool trace_rays = true;       // mark cells crossed by rays as free (fills gaps between floor points)
  // Only a ray this low above the floor proves a cell free: a higher ray may pass over a low
  // obstacle (a car bonnet at 0.9 m, a pallet) that stands in the band below it.
  double ray_max_height = 0.3;
  // Ray end points are de-duplicated per scan on voxels of this many grid cells: tracing every
  // point would cost ~10x more for the same free cells.
  int ray_voxel_cells = 2;
  bool deskew = true;  // place each point by the pose at its own time (needs per-point times)
  // Margin of unknown cells kept around what was observed when the grid is cropped.
  int margin_cells = 2;

  std::string validate() const;  // empty when valid, else names the field and the problem
};

// One scan in the world: points in the sensor frame, the sensor pose at the end of the scan
// and, when known, at its start (the previous scan's end pose) and each point's time as a
// fraction of the scan in [0, 1] (empty: no deskew, every point placed by pose_end).
struct FlattenScan {
  const std::vector<Eigen::Vector3d>* points = nullptr;
  std::vector<float> fraction;
  geometry::Pose3 pose_begin = geometry::Pose3::Identity();
  geometry::Pose3 pose_end = geometry::Pose3::Identity();
};

struct FlattenResult {
  geometry::OccupancyGrid grid;
  // The floor height under each grid cell (same layout as grid.cells; NaN where none was found).
  std::vector<float> floor;
  double floor_cell = 0.0;  // the floor cell size used (a whole number of grid cells)
  std::size_t scans = 0;
  std::size_t points_used = 0;
  std::size_t points_out_of_range = 0;
  std::size_t voxels = 0;            // distinct 3D voxels
  std::size_t floor_cells_grown = 0;  // floor cells reached by the growth from the scan origins
  std::size_t floor_cells_inherited = 0;
  std::size_t rays = 0;
  std::size_t occupied = 0, free = 0, unknown = 0;
  double seconds_accumulate = 0.0;  // placing points into voxels and tracing rays
  double seconds_classify = 0.0;    // floor growth and cell classification
  bool converged = false;           // true when a floor was found and the grid built
  std::string message;              // why not, when !converged

  double freeArea() const { return grid.freeArea(); }
  std::string summary() const;  // one line
};

// Accumulates scans one at a time, then builds the grid. The area (x, y in the world) must
// hold every scan origin grown by max_range; points outside it are dropped.
class Flattener {
 public:
  Flattener(const FlattenOptions& options, const Eigen::AlignedBox2d& area);
  ~Flattener();
  Flattener(const Flattener&) = delete;
  Flattener& operator=(const Flattener&) = delete;

  // The area that holds every origin of these poses, grown by max_range.
  static Eigen::AlignedBox2d areaFor(const std::vector<geometry::Pose3>& poses, const FlattenOptions& options);

  void addScan(const FlattenScan& scan);
  // Builds the grid (cropped to what was observed plus margin_cells). When no floor is found
  // below any scan origin, converged is false and the message says so.
  FlattenResult finish();

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace mapstation::mapping
