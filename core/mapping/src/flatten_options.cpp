#include <cmath>
#include <sstream>

#include "mapstation/mapping/flatten.hpp"

namespace mapstation::mapping {
namespace {

bool positive(double v) { return std::isfinite(v) && v > 0.0; }

}  // namespace

std::string FlattenOptions::validate() const {
  std::ostringstream problem;
  if (!positive(resolution)) problem << "resolution must be > 0 (got " << resolution << ")";
  else if (!positive(min_height)) problem << "min_height must be > 0 (got " << min_height << ")";
  else if (!std::isfinite(max_height) || max_height <= min_height)
    problem << "max_height must be > min_height (got " << max_height << " <= " << min_height << ")";
  else if (!positive(floor_cell) || floor_cell < resolution)
    problem << "floor_cell must be >= resolution (got " << floor_cell << ")";
  else if (!std::isfinite(max_floor_slope_deg) || max_floor_slope_deg < 0.0 || max_floor_slope_deg >= 80.0)
    problem << "max_floor_slope_deg must be in [0, 80) (got " << max_floor_slope_deg << ")";
  else if (!std::isfinite(floor_step_tolerance) || floor_step_tolerance < 0.0)
    problem << "floor_step_tolerance must be >= 0 (got " << floor_step_tolerance << ")";
  else if (!positive(floor_tolerance) || floor_tolerance > min_height)
    problem << "floor_tolerance must be > 0 and <= min_height (got " << floor_tolerance << ")";
  else if (min_floor_points < 1) problem << "min_floor_points must be >= 1 (got " << min_floor_points << ")";
  else if (min_obstacle_points < 1) problem << "min_obstacle_points must be >= 1 (got " << min_obstacle_points << ")";
  else if (!std::isfinite(min_range) || min_range < 0.0) problem << "min_range must be >= 0 (got " << min_range << ")";
  else if (!positive(max_range) || max_range <= min_range)
    problem << "max_range must be > min_range (got " << max_range << ")";
  else if (!positive(ray_max_height) || ray_max_height > max_height)
    problem << "ray_max_height must be > 0 and <= max_height (got " << ray_max_height << ")";
  else if (ray_voxel_cells < 1) problem << "ray_voxel_cells must be >= 1 (got " << ray_voxel_cells << ")";
  else if (margin_cells < 0) problem << "margin_cells must be >= 0 (got " << margin_cells << ")";
  else if (max_range / resolution > 1e6) problem << "max_range / resolution is too large (over a million cells)";
  return problem.str();
}

}  // namespace mapstation::mapping
