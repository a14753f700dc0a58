#pragma once
// Full-coverage path planning for a disc robot on an occupancy grid, minimising coverage time:
// configuration space -> simplified polygons -> boustrophedon decompositions along the dominant
// edge directions -> per cell the candidate sweeps -> the cell order as an E-GTSP (one cluster per
// cell, one node per sweep) solved by a memetic algorithm -> one path with collision-free
// transfers -> short fill-in runs for what the sweeps left -> times by the rest-to-rest model.
// The baselines of the benchmark run through the same machinery (PlannerVariant).
#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "mapstation/common/run_summary.hpp"
#include "mapstation/geometry/occupancy_grid.hpp"
#include "mapstation/planning/boustrophedon_decomposition.hpp"
#include "mapstation/planning/configuration_space.hpp"
#include "mapstation/planning/gtsp_memetic.hpp"
#include "mapstation/planning/time_model.hpp"
#include "mapstation/planning/uncovered_area.hpp"

namespace mapstation::planning {

enum class PlannerVariant {
  Full,          // (c) every candidate decomposition and sweep direction per cell, memetic E-GTSP order
  OneDirection,  // (b) the dominant-direction decomposition, each cell only its best direction, E-GTSP order
  GlobalGreedy,  // (a) the dominant-direction decomposition and direction everywhere, greedy nearest cell
  NaiveLanes,    // (d) lanes along the better map axis over the whole region, greedy nearest lane
};
const char* plannerVariantName(PlannerVariant v);

struct CoveragePlanOptions {
  double radius = 0.25;    // coverage (and robot) radius, m: the seed's 0.5 m circle
  KinematicLimits limits;  // v_max 1 m/s, a_max 0.3 m/s²
  double overlap = 0.0;    // fraction of the coverage diameter neighbouring lanes share, [0, 0.9]
  std::optional<Eigen::Vector2d> start;  // map frame, m; none: the plan starts where it likes
  std::uint64_t seed = 1;
  // The tour search stops on a generation budget (deterministic: the same plan on any machine) or
  // when it stalls. time_limit_s > 0 is a wall-clock cap on the whole plan that may only shorten
  // the search (the plan's `termination` then says "time limit"); 0: none.
  int tour_generations = 150;
  double time_limit_s = 0.0;
  PlannerVariant variant = PlannerVariant::Full;
  // Fill-in runs continue until this fraction of the reachable configuration space is covered.
  double coverage_target = 0.995;
  // The full planner joins neighbouring lanes by rounded U-turns where the free space allows.
  bool rounded_turns = true;
  int max_directions = 4;             // candidate sweep directions (dominant edge directions)
  // Decompositions the full planner compares (along the strongest directions): each costs a
  // sweep generation and a tour, so the rest of the directions serve as per-cell sweeps only.
  std::size_t max_decompositions = 2;
  double simplify_tolerance_cells = 1.5;  // Douglas-Peucker tolerance of the polygonization
  // Cells smaller than this many lane-spacings squared are merged into a neighbour.
  double min_cell_lane_areas = 2.0;
  // Per cell, sweep directions whose best sweep takes more than (1 + slack) x the cell's best
  // + 20·slack s are dropped before the tour search (negative: keep all).
  double sweep_keep_slack = 0.15;
  // With the slack, a direction other than the cell's own is not swept when an estimate of its
  // sweep (its lanes at v_max plus its runs times the turn cost of the cell's own sweep) is more
  // than (1 + margin) x the slack's limit, and its second start corner is not swept when the first
  // sweep is more than (1 + variant margin) x over the limit (negative: sweep it all). The limit
  // is the one of the best sweep so far, so only directions far beyond the slack are left out.
  double sweep_prescreen_margin = 0.6;
  double sweep_variant_margin = 0.15;
  // "Fewer, longer lanes": obstacles whose configuration-space hole is at most this many
  // lane-spacings squared do not split cells (the lanes bend around them; 0: every obstacle
  // splits), and cells go on through critical points where their sweep continues (false: a new
  // cell at every critical point, the textbook decomposition).
  double small_obstacle_lane_areas = 4.0;
  bool continue_cells = true;
  // With continue_cells, the full planner also decomposes the textbook way (a new cell at every
  // critical point) along each direction, and plans on that decomposition only when it has at
  // most this many times the cells of the continuing one (negative: always).
  double textbook_cell_ratio = 2.0;
  // Every decomposition gets a greedy tour; the memetic search runs on this many of them, those
  // with the fastest greedy tours.
  std::size_t searched_decompositions = 1;
  // The full planner completes (transfers, rounded corners, fill-in) the plans of this many
  // decompositions, those with the fastest tours, and keeps the fastest plan by the time model
  // (the tour cost leaves out the fill-in a decomposition's lanes need); the best two of those
  // get their transfers' exact times and a reworked order first.
  std::size_t completed_decompositions = 4;
  // Of those, only the ones whose tour costs at most (1 + slack) x the best tour's are completed
  // (negative: all of them).
  double complete_slack = 0.15;
  // The runner-up plan is refined only when it takes at most (1 + slack) x the best plan's time
  // (negative: always).
  double refine_slack = 0.05;
  // Besides the map's dominant directions, each cell tries its own outline's strongest edge
  // direction and its perpendicular (full and one-direction planners).
  bool cell_directions = true;
  // Working grid (issue 21, fine maps; working_grid.hpp): a map finer than a quarter of the radius
  // is planned on a coarser grid built conservatively from it and judged on it.
  bool working_grid = true;
  // The least coverage on the map a working-grid plan may have; below it the map itself is planned
  // (slower, never less covered for the speed).
  double working_grid_coverage_floor = 0.99;
  // Planned on the bounding box of the free cells, then on that of the reachable ones (issue 21:
  // most real maps are mostly unknown around the floor, free specks and rooms the robot cannot
  // reach lie far from the rest, and every phase scans or allocates the whole grid), each when it
  // saves a tenth of the cells; the plan is reported on the map as if planned on the whole of it.
  // (A working-grid plan is judged on the map's free box either way: the same figures.)
  bool crop_to_free_box = true;
  std::string validate() const;
};

struct PlanCell {
  double angle = 0.0;  // chosen sweep direction (rad, map grid frame)
  int variant = 0;
  std::size_t first_vertex = 0, last_vertex = 0;  // the sweep within the path
};

struct CoveragePlan {
  // The path in the map frame (m) with the time at each vertex (s).
  std::vector<Eigen::Vector2d> path;
  std::vector<double> t;
  std::vector<double> speed;  // per vertex, m/s, by the same time model (0 where the robot stops)
  std::vector<std::uint8_t> fill_in;  // per vertex: 1 when it belongs to a fill-in run

  double coverage_time_s = 0.0, length_m = 0.0;
  int turns = 0;                      // full stops at sharp turns
  double covered_fraction = 0.0;      // of the reachable eroded free area
  double covered_before_fill_in = 0.0;
  double reachable_area_m2 = 0.0, free_area_m2 = 0.0, cspace_area_m2 = 0.0;
  std::size_t collisions = 0;
  double min_clearance_m = 0.0;
  int fill_in_runs = 0;
  bool start_snapped = false;
  UncoveredArea uncovered;  // the free area the final path leaves uncovered, by reason

  std::vector<double> directions;    // candidate sweep directions (rad)
  Decomposition decomposition;       // the decomposition used (empty for NaiveLanes)
  std::vector<PlanCell> cell_sweeps; // in visiting order
  std::size_t sweep_candidates = 0;  // E-GTSP nodes
  // Over every decomposition: the sweeps built (before the keep slack), and the directions the
  // prescreens did not sweep in full (sweep_prescreen_margin, sweep_variant_margin).
  std::size_t sweeps_built = 0, sweep_directions_prescreened = 0;
  // Decompositions compared by their tours, and how many of them were completed into plans (the
  // others' tours were more than complete_slack slower than the best).
  std::size_t decompositions_tried = 0, decompositions_completed = 0;
  int polygon_vertices = 0;
  std::size_t small_obstacles_ignored = 0;  // holes that did not split cells (lanes bend around them)
  GtspResult tour;

  std::string variant;
  double runtime_s = 0.0;
  double cpu_s = 0.0;  // CPU seconds of the planning thread (the load of other processes left out)
  std::vector<std::pair<std::string, double>> timings;  // per phase: CPU seconds of the planning thread
  std::string termination;  // what stopped the tour search: "generation budget", "stalled", "time limit", ...
  int tour_generations_given = 0;  // options.tour_generations; tour.generations is what ran
  std::string summary() const;
  // The shared vocabulary (plan_run_summary.cpp): a stalled search (or one with nothing to
  // search: trivial, greedy, lanes) is Converged, a budget or time limit Stopped; generations
  // given vs run; the phases' seconds.
  common::RunSummary run() const;
  std::string uncoveredSummary() const;  // the uncovered free area in m² by reason, one line

  // Grid geometry, for drawing and for map<->grid conversions.
  int width = 0, height = 0;
  double resolution = 0.05, origin_x = 0.0, origin_y = 0.0, origin_yaw = 0.0;
  // Working grid (issue 21): the resolution the plan was made on; 0 when it is the map's own.
  double working_resolution = 0.0;
};

// `nogo` is empty or one byte per grid cell (row 0 = bottom, 1 = no-go). Throws PlanningError for
// a map that cannot be planned on and std::invalid_argument for bad options.
CoveragePlan planCoverage(const geometry::OccupancyGrid& grid, const std::vector<std::uint8_t>& nogo,
                          const CoveragePlanOptions& options);

}  // namespace mapstation::planning
