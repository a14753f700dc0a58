#pragma once
// A coarser working grid for maps finer than a disc robot needs (issue 21: a 0.02 m map costs six
// times the cells per m² of a 0.05 m one, and every phase of the planner scales with the cells).
// The plan is made on the working grid and judged on the map: collisions, coverage and the
// uncovered area are counted on the map's own configuration space, as the checker counts them.
//
// Conservative by construction: a working cell is an obstacle when the map cell at its centre is
// not free (or no-go), or when it reaches past the map's edge; then a repair blocks free working
// cells next to obstacles until every map cell under a cell of the working configuration space
// lies in the map's configuration space (clearance >= the radius, no tolerance used). A path that
// stays in the working configuration space (the planner's paths do: lanes, transfers and curves
// are checked against it) therefore keeps the robot's disc in free map cells; the judgement on
// the map says so for every plan, and a plan that would collide there is not returned.
#include <cstdint>
#include <optional>
#include <vector>

#include "mapstation/geometry/occupancy_grid.hpp"
#include "mapstation/planning/configuration_space.hpp"
#include "mapstation/planning/coverage_planner.hpp"

namespace mapstation::planning {

// The working cell: the finest integer multiple of the map's resolution at least an eighth of the
// radius (0.03125 m for the usual 0.25 m robot: 0.02 m maps plan at 0.04 m, 0.03 m maps at
// 0.06 m, 0.05 m maps as they are). The integer factor nests map cells in working cells exactly,
// which the construction needs. An eighth of the radius: the cells per m² fall with the square of
// the factor while the working grid's coarser coverage count (half a working cell of tolerance)
// and its configuration space (up to a working cell short of the map's along the walls) cost
// coverage on the map that the lanes have to make up: sim_aws_small_warehouse (0.02 m) took
// 905 s planned on the map, 1056 s at 0.06 m and 1002 s at 0.04 m with the lanes closed up.
// Returns 1 when the map is planned as it is.
int workingGridFactor(double map_resolution, double radius);

struct WorkingGrid {
  int factor = 1;                 // map cells per working cell along each axis
  geometry::OccupancyGrid grid;   // same origin and yaw as the map; resolution = factor x the map's
  std::size_t obstacle_cells = 0; // before the repair: a non-free map cell at the centre, or off the map
  std::size_t repaired_cells = 0; // free working cells blocked so the configuration space stays inside the map's
};

// `map_cs` is the map's own configuration space (buildConfigurationSpace of `map` and its no-go
// mask): its free mask and clearance decide. factor >= 2.
WorkingGrid buildWorkingGrid(const geometry::OccupancyGrid& map, const ConfigurationSpace& map_cs, double radius,
                             int factor);

// planCoverage's front end for fine maps: with options.working_grid and a factor above 1, plans
// on the working grid and returns that plan judged on `map` (collisions, coverage, clearance and
// the uncovered area on the map's configuration space; covered_before_fill_in stays the working
// grid's figure; grid geometry and decomposition labels in map cells). The map's configuration
// space (the judge) and the working grid are built on the bounding box of the free cells, on
// working-cell boundaries, when that saves a tenth of the cells: the same cells as on the whole
// map, so the same plan. Returns nullopt to plan on the map itself: a coarse enough map, a start
// outside the free cells' box or one the working grid has no room for, a plan that would
// collide on the map (none seen on the benchmark maps; the fallback keeps the guarantee), or one
// that would cover under 99 % of the map (a hall an odd number of map cells off the working cells).
// Throws what planCoverage throws for a map that cannot be planned on.
std::optional<CoveragePlan> planOnWorkingGrid(const geometry::OccupancyGrid& map, const std::vector<std::uint8_t>& nogo,
                                              const CoveragePlanOptions& options);

}  // namespace mapstation::planning
