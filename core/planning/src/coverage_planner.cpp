#include "mapstation/planning/coverage_planner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <limits>
#include <memory>
#include <stdexcept>

#include "mapstation/planning/cell_sweeps.hpp"
#include "mapstation/planning/corner_rounding.hpp"
#include "mapstation/planning/coverage_check.hpp"
#include "mapstation/planning/grid_paths.hpp"
#include "mapstation/planning/plan_output.hpp"
#include "mapstation/planning/polygonization.hpp"
#include "mapstation/planning/working_grid.hpp"  // working grid (issue 21)
#include "free_box.hpp"
#include "sweep_candidates.hpp"
#include "transfer_estimator.hpp"

namespace mapstation::planning {
namespace {

using Clock = std::chrono::steady_clock;
using Vec = Eigen::Vector2d;
constexpr double kInf = std::numeric_limits<double>::infinity();

double seconds(Clock::time_point since) { return std::chrono::duration<double>(Clock::now() - since).count(); }


// CPU time of the calling thread (s): what the plan costs, whatever else runs on the machine.
double threadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// The phases are timed in CPU seconds of the planning thread too: on a loaded machine the wall
// clock says more about the other processes than about where the plan's time goes.
double cpuSince(double since) { return threadCpuSeconds() - since; }

// Map frame <-> local frame (metres from the lower-left corner of cell (0, 0), grid axes).
struct Frame {
  double ox, oy, c, s;
  explicit Frame(const geometry::OccupancyGrid& g)
      : ox(g.origin_x), oy(g.origin_y), c(std::cos(g.origin_yaw)), s(std::sin(g.origin_yaw)) {}
  Vec toLocal(const Vec& p) const {
    const Vec d = p - Vec(ox, oy);
    return {c * d.x() + s * d.y(), -s * d.x() + c * d.y()};
  }
  Vec toWorld(const Vec& p) const { return {ox + c * p.x() - s * p.y(), oy + s * p.x() + c * p.y()}; }
};

// Appends `piece` to `path` joined by a collision-free link from path.back().
bool appendLinked(std::vector<Vec>& path, std::vector<std::uint8_t>& fill, const std::vector<Vec>& piece,
                  GridPaths& paths, std::uint8_t flag) {
  if (piece.empty()) return true;
  if (!path.empty()) {
    // Transfers (flag 0) recur in every completed plan; fill-in links do not.
    const auto link = flag == 0 ? paths.connectCached(path.back(), piece.front()) : paths.connect(path.back(), piece.front());
    if (!link) return false;
    for (std::size_t i = 1; i + 1 < link->size(); ++i) path.push_back((*link)[i]), fill.push_back(flag);
  }
  for (const Vec& p : piece) {
    if (path.empty() || (path.back() - p).norm() > 1e-9) path.push_back(p), fill.push_back(flag);
  }
  return true;
}

// Short runs to the nearest uncovered cell until `target` of the reachable cells are covered.
// `disc` holds what `path` covers (`covered` reachable cells of it).
int fillIn(const ConfigurationSpace& cs, GridPaths& paths, std::vector<Vec>& path, std::vector<std::uint8_t>& fill,
           double target, SweptDisc& disc, std::size_t covered) {
  const auto need = static_cast<std::size_t>(std::ceil(target * static_cast<double>(cs.reachable_cells)));
  std::vector<int> open;
  const int w = cs.reachable.width;
  for (std::size_t i = 0; i < cs.reachable.v.size(); ++i) {
    if (cs.reachable.v[i] && !disc.covered().v[i]) open.push_back(static_cast<int>(i));
  }
  int runs = 0;
  std::size_t unreachable = 0;
  while (covered + unreachable < need && !open.empty()) {
    const Vec here = path.empty() ? cs.centre(open[0] % w, open[0] / w) : path.back();
    std::size_t best = 0;
    double best_d = kInf;
    for (std::size_t k = 0; k < open.size();) {
      if (disc.covered().v[open[k]]) {
        open[k] = open.back();
        open.pop_back();
        continue;
      }
      const double d = (cs.centre(open[k] % w, open[k] / w) - here).squaredNorm();
      if (d < best_d) best_d = d, best = k;
      ++k;
    }
    if (open.empty()) break;
    const Vec goal = cs.centre(open[best] % w, open[best] / w);
    const std::size_t before = path.size();
    if (!appendLinked(path, fill, {goal}, paths, 1)) {
      open[best] = open.back();
      open.pop_back();
      ++unreachable;
      continue;
    }
    std::vector<Vec> added(path.begin() + static_cast<long>(before > 0 ? before - 1 : 0), path.end());
    covered += disc.addPath(added, cs.reachable);
    ++runs;
  }
  return runs;
}

// (d): lanes along one axis over the whole region, greedy nearest lane end.
std::vector<Vec> naiveLanes(const ConfigurationSpace& cs, GridPaths& paths, double angle, double spacing,
                            const std::optional<Vec>& start, std::vector<std::uint8_t>& fill) {
  std::vector<Eigen::Vector2i> pixels;
  for (int y = 0; y < cs.reachable.height; ++y)
    for (int x = 0; x < cs.reachable.width; ++x)
      if (cs.reachable.on(x, y)) pixels.emplace_back(x, y);
  const CellLanes lanes = computeLanes(pixels, [&](int x, int y) { return cs.reachable.on(x, y); }, angle, spacing,
                                       cs.resolution);
  std::vector<Segment> runs;
  for (const auto& lane : lanes.lanes) runs.insert(runs.end(), lane.begin(), lane.end());
  std::vector<char> done(runs.size(), 0);
  std::vector<Vec> path;
  if (start) path.push_back(*start), fill.push_back(0);
  for (std::size_t step = 0; step < runs.size(); ++step) {
    const Vec here = path.empty() ? runs[0].first : path.back();
    double best = kInf;
    std::size_t pick = 0;
    bool flip = false;
    for (std::size_t r = 0; r < runs.size(); ++r) {
      if (done[r]) continue;
      const double d1 = (runs[r].first - here).squaredNorm(), d2 = (runs[r].second - here).squaredNorm();
      if (d1 < best) best = d1, pick = r, flip = false;
      if (d2 < best) best = d2, pick = r, flip = true;
    }
    done[pick] = 1;
    const Segment& s = runs[pick];
    appendLinked(path, fill, flip ? std::vector<Vec>{s.second, s.first} : std::vector<Vec>{s.first, s.second}, paths, 0);
  }
  return path;
}

// The planner itself, on the grid as it is given (planCoverage's front ends crop or coarsen it).
CoveragePlan planOnGrid(const geometry::OccupancyGrid& grid, const std::vector<std::uint8_t>& nogo,
                        const CoveragePlanOptions& options);

// planCoverage's front end: the map cropped to its free cells' box (free_box.hpp: the same
// configuration space cell for cell) when that saves a tenth of the cells, the plan's grid
// geometry and decomposition labels put back on the map. nullopt: plan on the map as it is.
std::optional<CoveragePlan> planOnFreeBox(const geometry::OccupancyGrid& grid, const std::vector<std::uint8_t>& nogo,
                                          const CoveragePlanOptions& options) {
  if (!options.crop_to_free_box) return std::nullopt;
  const auto t_all = Clock::now();
  const double cpu_start = threadCpuSeconds();
  const GridBox box = freeBox(grid, nogo);
  if (static_cast<double>(box.w) * box.h > 0.9 * static_cast<double>(grid.width) * grid.height) return std::nullopt;
  if (options.start) {
    const Vec l = Frame(grid).toLocal(*options.start) / grid.resolution;
    if (!box.contains(l.x(), l.y())) return std::nullopt;  // on no free cell: the map's own error
  }
  const geometry::OccupancyGrid cropped = cropGrid(grid, box);
  const std::vector<std::uint8_t> cropped_nogo = cropMask(nogo, grid.width, box);
  const double crop_s = cpuSince(cpu_start);
  CoveragePlan plan = planOnGrid(cropped, cropped_nogo, options);
  plan.decomposition.label = uncropLabels(plan.decomposition.label, box, grid.width, grid.height);
  plan.width = grid.width, plan.height = grid.height, plan.resolution = grid.resolution;
  plan.origin_x = grid.origin_x, plan.origin_y = grid.origin_y, plan.origin_yaw = grid.origin_yaw;
  plan.timings.insert(plan.timings.begin(), {"crop to the free cells", crop_s});
  plan.cpu_s = threadCpuSeconds() - cpu_start;
  plan.runtime_s = seconds(t_all);
  return plan;
}

}  // namespace

CoveragePlan planCoverage(const geometry::OccupancyGrid& grid, const std::vector<std::uint8_t>& nogo,
                          const CoveragePlanOptions& options) {
  if (const std::string problem = options.validate(); !problem.empty()) throw std::invalid_argument(problem);
  // Before the front ends read it (the configuration space says the same for a plan on the map).
  if (!nogo.empty() && nogo.size() != grid.cells.size()) {
    throw PlanningError("the no-go mask is " + std::to_string(nogo.size()) + " cells, the map " +
                        std::to_string(grid.cells.size()));
  }
  // Working grid (issue 21, fine maps; working_grid.hpp): planned on a coarser grid, judged on this one.
  if (auto on_working_grid = planOnWorkingGrid(grid, nogo, options)) return std::move(*on_working_grid);
  if (auto on_box = planOnFreeBox(grid, nogo, options)) return std::move(*on_box);
  return planOnGrid(grid, nogo, options);
}

namespace {

CoveragePlan planOnGrid(const geometry::OccupancyGrid& grid, const std::vector<std::uint8_t>& nogo,
                        const CoveragePlanOptions& options) {
  const auto t_all = Clock::now();
  const double cpu_start = threadCpuSeconds();
  CoveragePlan plan;
  plan.variant = plannerVariantName(options.variant);
  plan.width = grid.width, plan.height = grid.height, plan.resolution = grid.resolution;
  plan.origin_x = grid.origin_x, plan.origin_y = grid.origin_y, plan.origin_yaw = grid.origin_yaw;
  const Frame frame(grid);
  const auto phase = [&](const char* name, double since) { plan.timings.emplace_back(name, cpuSince(since)); };

  double t = threadCpuSeconds();
  std::optional<Vec> start_local;
  if (options.start) start_local = frame.toLocal(*options.start);
  const ConfigurationSpace map_cs = buildConfigurationSpace(grid, nogo, options.radius, start_local);
  plan.start_snapped = map_cs.start_snapped;
  const double cell_area = grid.resolution * grid.resolution;
  plan.free_area_m2 = map_cs.free.count() * cell_area;
  plan.cspace_area_m2 = map_cs.cspace_cells * cell_area;
  plan.reachable_area_m2 = map_cs.reachable_cells * cell_area;
  // Planned on the box of the reachable cells (free_box.hpp) when that saves a tenth of the cells:
  // free specks and rooms the robot cannot reach may lie far from the part it covers, and the
  // phases below scan and allocate their whole grid. Two cells of margin: nothing is reachable
  // beyond it. The path comes back into the map's frame for the checks, made on the whole map.
  const GridBox reach_box = reachableBox(map_cs, 2);
  const bool reach_crop = options.crop_to_free_box && static_cast<double>(reach_box.w) * reach_box.h <=
                                                         0.9 * static_cast<double>(grid.width) * grid.height;
  ConfigurationSpace cropped_cs;
  if (reach_crop) cropped_cs = cropConfigurationSpace(map_cs, reach_box);
  const ConfigurationSpace& cs = reach_crop ? cropped_cs : map_cs;
  const Vec crop_offset = reach_crop ? Vec(Vec(reach_box.x0, reach_box.y0) * grid.resolution) : Vec(Vec::Zero());
  phase("configuration space", t);

  const double spacing = 2.0 * options.radius * (1.0 - options.overlap);
  GridPaths paths(cs.reachable, cs.resolution);
  // Sharp corners as curves (corner_rounding.hpp): the full planner, with its rounded turns.
  const bool round_corners = options.rounded_turns && options.variant == PlannerVariant::Full;
  std::vector<Vec> path;
  std::vector<std::uint8_t> fill;
  // Fill-in up to the coverage target; with rounded corners the fill-in runs' corners are rounded
  // too and what the arcs leave uncovered is filled in again (a few rounds: each adds only the
  // runs the previous rounding cost). Returns the runs; `covered_before` gets the fraction the
  // path covered before.
  const auto fillInRounded = [&](std::vector<Vec>& p, std::vector<std::uint8_t>& f, double& covered_before) {
    // What the path covers before the fill-in: swept once. The rounding below changes the path
    // from the first fill-in vertex on only (the vertices before it stay), so each round sweeps
    // the new tail onto a copy of it instead of the whole path again (the same cells).
    SweptDisc before(cs.reachable.width, cs.reachable.height, cs.resolution, cs.radius);
    const std::size_t before_cells = before.addPath(p, cs.reachable);
    covered_before = cs.reachable_cells ? static_cast<double>(before_cells) / cs.reachable_cells : 0.0;
    SweptDisc disc = before;
    int runs = fillIn(cs, paths, p, f, options.coverage_target, disc, before_cells);
    for (int round = 0; round < 3 && round_corners && runs > 0; ++round) {
      const auto first_fill = static_cast<std::size_t>(std::find(f.begin(), f.end(), 1) - f.begin());
      if (first_fill >= p.size()) break;
      if (roundCorners(p, &f, paths, options.limits, {}, first_fill).rounded == 0) break;
      const auto tail_from = static_cast<std::size_t>(std::find(f.begin(), f.end(), 1) - f.begin());
      disc = before;
      std::size_t covered = before_cells;
      if (tail_from < p.size()) {
        const std::vector<Vec> tail(p.begin() + static_cast<long>(tail_from > 0 ? tail_from - 1 : 0), p.end());
        covered += disc.addPath(tail, cs.reachable);
      }
      const int more = fillIn(cs, paths, p, f, options.coverage_target, disc, covered);
      runs += more;
      if (more == 0) break;
    }
    return runs;
  };

  if (options.variant == PlannerVariant::NaiveLanes) {
    t = threadCpuSeconds();
    double best = kInf;
    for (double angle : {0.0, M_PI / 2.0}) {
      std::vector<std::uint8_t> f;
      std::vector<Vec> p = naiveLanes(cs, paths, angle, spacing, cs.start, f);
      SweptDisc disc(cs.reachable.width, cs.reachable.height, cs.resolution, cs.radius);
      const std::size_t covered = disc.addPath(p, cs.reachable);
      fillIn(cs, paths, p, f, 0.0, disc, covered);
      const double time = pathTime(p, options.limits);
      if (time < best) best = time, path = std::move(p), fill = std::move(f), plan.directions = {angle};
    }
    phase("lanes", t);
    t = threadCpuSeconds();
    plan.fill_in_runs = fillInRounded(path, fill, plan.covered_before_fill_in);
    phase("fill-in", t);
  } else {
    t = threadCpuSeconds();
    const Polygonization poly = polygonize(cs.reachable, options.simplify_tolerance_cells);
    plan.polygon_vertices = static_cast<int>(poly.vertices);
    plan.directions = dominantDirections(poly, options.max_directions);
    phase("polygonization", t);

    t = threadCpuSeconds();
    const auto min_cells = static_cast<std::size_t>(options.min_cell_lane_areas * spacing * spacing / cell_area);
    Mask shape = poly.simplified;
    plan.small_obstacles_ignored = fillSmallHoles(
        shape, static_cast<std::size_t>(options.small_obstacle_lane_areas * spacing * spacing / cell_area));
    // (a) and (b) decompose along the dominant direction only. The full planner tries the
    // decomposition of every candidate direction and keeps the one whose tour is fastest: its set
    // includes the dominant one, so it can only gain on (b).
    std::vector<double> decomposition_angles = {plan.directions.front()};
    if (options.variant == PlannerVariant::Full) {
      decomposition_angles.assign(plan.directions.begin(),
                                  plan.directions.begin() + std::min<std::size_t>(plan.directions.size(), options.max_decompositions));
    }
    struct Candidate {
      Decomposition decomposition;
      NodeSet nodes;
      std::unique_ptr<TransferEstimator> transfers;
      GtspInstance instance;
      GtspResult tour;
    };
    std::vector<std::unique_ptr<Candidate>> candidates;
    double decompose_s = 0.0, sweeps_s = 0.0, transfer_s = 0.0, tour_s = 0.0;
    // The wall-clock limit (when given) is shared out over the remaining searches; it can only cut
    // a search short, never lengthen it.
    bool time_limited = false;
    const auto limit_share = [&](double parts) {
      if (options.time_limit_s <= 0.0) return 0.0;
      return std::max(1e-3, (options.time_limit_s - seconds(t_all)) / parts);
    };
    // Continuing cells through critical points wins on cluttered real maps (fewer cells and
    // transfers) and loses on floor plans of rooms and doors (a cell running on through a door
    // sweeps with detours at every other lane end): the full planner decomposes both ways and
    // keeps the faster tour; (a) and (b) take the continuing one when it is asked for.
    struct Way {
      double angle;
      bool continuing;
      Decomposition decomposition;
    };
    std::vector<Way> ways;
    for (double angle : decomposition_angles) {
      double tp = threadCpuSeconds();
      if (options.variant != PlannerVariant::Full || !options.continue_cells) {
        ways.push_back({angle, options.continue_cells, decompose(shape, cs.reachable, angle, min_cells, options.continue_cells)});
      } else {
        const SweepColumns columns = sweepColumns(shape, angle);  // the same sweep line for both
        Decomposition textbook = decompose(columns, cs.reachable, min_cells, false);
        Decomposition continuing = decompose(columns, cs.reachable, min_cells, true);
        // A textbook decomposition with many more cells than the continuing one is split by
        // clutter, not by rooms: its sweeps (twice the cells, the most costly part of a
        // candidate) are not made. On the 32 benchmark maps the textbook ones kept had at most
        // 1.87 times the cells of the continuing one; on the cluttered maps 2.2 to 4 times, and
        // those never gave the plan kept.
        if (options.textbook_cell_ratio < 0.0 ||
            textbook.cell_count <= options.textbook_cell_ratio * continuing.cell_count)
          ways.push_back({angle, false, std::move(textbook)});
        ways.push_back({angle, true, std::move(continuing)});
      }
      decompose_s += cpuSince(tp);
    }
    RampedUTurns turns(options.limits);  // the U-turn shapes, by lane gap: the same few in every cell
    for (Way& way : ways) {
      auto c = std::make_unique<Candidate>();
      c->decomposition = std::move(way.decomposition);
      double tp = threadCpuSeconds();
      c->nodes = buildSweeps(c->decomposition, cs, paths, plan.directions, options.variant, spacing, options.limits,
                             options.rounded_turns && options.variant == PlannerVariant::Full,
                             SweepKeep{options.sweep_keep_slack, options.sweep_prescreen_margin,
                                       options.sweep_variant_margin},
                             options.cell_directions, turns);
      sweeps_s += cpuSince(tp);
      tp = threadCpuSeconds();
      c->transfers = std::make_unique<TransferEstimator>(cs, c->decomposition, c->nodes, cs.start, options.limits);
      const TransferEstimator* tr = c->transfers.get();
      const NodeSet* ns = &c->nodes;
      c->instance.clusters = c->nodes.clusters;
      c->instance.cluster_position = c->nodes.cluster_position;
      c->instance.transfer = [tr](int a, int b) { return tr->time(a, b); };
      c->instance.start_transfer = [tr](int b) { return tr->startTime(b); };
      c->instance.node_cost = [ns](int b) { return ns->sweeps[b].time; };
      transfer_s += cpuSince(tp);
      tp = threadCpuSeconds();
      c->tour = solveGtspGreedy(c->instance);
      tour_s += cpuSince(tp);
      candidates.push_back(std::move(c));
    }
    // The memetic search (most of the planning time) only for the decompositions whose greedy
    // tour is among the fastest: the greedy order ranks them well enough at a fraction of the cost.
    if (options.variant != PlannerVariant::GlobalGreedy) {
      std::vector<std::size_t> rank(candidates.size());
      for (std::size_t i = 0; i < rank.size(); ++i) rank[i] = i;
      std::stable_sort(rank.begin(), rank.end(),
                       [&](std::size_t a, std::size_t b) { return candidates[a]->tour.cost < candidates[b]->tour.cost; });
      rank.resize(std::min(rank.size(), options.searched_decompositions));
      std::size_t searches_left = rank.size() + 1;
      for (std::size_t i : rank) {
        double tp = threadCpuSeconds();
        GtspOptions g;
        g.seed = options.seed;
        g.max_generations = options.tour_generations;
        g.time_limit_s = limit_share(static_cast<double>(searches_left));
        GtspResult r = solveGtspMemetic(candidates[i]->instance, g);
        time_limited |= r.termination == "time limit";
        if (r.cost <= candidates[i]->tour.cost) candidates[i]->tour = std::move(r);
        tour_s += cpuSince(tp);
        --searches_left;
      }
    }
    // The tour costs leave out the fill-in (what a decomposition's lanes miss) and the rounding
    // of the transfers: the full planner completes the plans of its best few decompositions and
    // keeps the one the time model drives fastest.
    std::vector<std::size_t> order(candidates.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return candidates[a]->tour.cost < candidates[b]->tour.cost; });
    order.resize(options.variant == PlannerVariant::Full ? std::min(order.size(), options.completed_decompositions) : 1);
    // With more than one decomposition in the running, the unrefined plans compete too (a
    // refinement can lose), even when the slack below leaves one.
    const bool rank_completed = order.size() > 1;
    // A decomposition whose tour is far slower than the best one's does not win once completed:
    // its completion is left out. On the 32 benchmark maps 15 % kept every plan as it was, with
    // the lane changes of issue 21 merged too (10 % lost three maps there).
    if (options.complete_slack >= 0.0 && !order.empty()) {
      const double limit = candidates[order.front()]->tour.cost * (1.0 + options.complete_slack);
      order.erase(std::remove_if(order.begin() + 1, order.end(),
                                 [&](std::size_t i) { return candidates[i]->tour.cost > limit; }),
                  order.end());
    }
    struct Completed {
      std::vector<Vec> path;
      std::vector<std::uint8_t> fill;
      std::vector<PlanCell> cells;
      int fill_in_runs = 0;
      double covered_before = 0.0, time = kInf;
      std::size_t candidate = 0;
    };
    Completed winner;
    double refine_s = 0.0, assembly_s = 0.0, fill_s = 0.0;
    const auto refine = [&](Candidate& chosen) {
      // The estimates ignore the stops of a winding transfer: replace them by the times of the real
      // collision-free paths along the tour (cached) and let the solver rework the order, until the
      // tour keeps its transfers.
      double tp = threadCpuSeconds();
      if (options.variant != PlannerVariant::GlobalGreedy) {
        for (int round = 0; round < 3; ++round) {
          int added = 0;
          for (std::size_t p = 1; p < chosen.tour.nodes.size(); ++p) {
            const int a = chosen.tour.nodes[p - 1], b = chosen.tour.nodes[p];
            if (chosen.transfers->hasExact(a, b)) continue;
            const auto link = paths.connectCached(chosen.nodes.sweeps[a].path.back(), chosen.nodes.sweeps[b].path.front());
            if (!link) continue;
            chosen.transfers->setExact(a, b, pathTime(*link, options.limits));
            ++added;
          }
          if (added == 0) break;
          GtspOptions g;
          g.seed = options.seed + 1 + round;
          g.max_generations = options.tour_generations / 3;
          g.time_limit_s = limit_share(3.0 - round);
          g.stall_generations = 20;
          g.warm_start = chosen.tour.order;
          const GtspResult again = solveGtspMemetic(chosen.instance, g);
          time_limited |= again.termination == "time limit";
          const double old_cost = tourCost(chosen.instance, chosen.tour.nodes);
          if (again.cost < old_cost) {
            const double initial = chosen.tour.initial_cost;
            chosen.tour = again;
            chosen.tour.initial_cost = initial;
          } else {
            chosen.tour.cost = old_cost;
          }
        }
      }
      refine_s += cpuSince(tp);
    };
    const auto complete = [&](std::size_t which) {
      Candidate& chosen = *candidates[which];
      double tp = threadCpuSeconds();
      Completed done;
      done.candidate = which;
      if (cs.start) done.path.push_back(*cs.start), done.fill.push_back(0);
      for (int node : chosen.tour.nodes) {
        const Sweep& s = chosen.nodes.sweeps[node];
        PlanCell pc;
        pc.angle = s.angle;
        pc.variant = s.variant;
        if (!appendLinked(done.path, done.fill, s.path, paths, 0)) continue;  // cannot happen within one component
        pc.last_vertex = done.path.size() - 1;
        pc.first_vertex = done.path.size() >= s.path.size() ? done.path.size() - s.path.size() : 0;
        done.cells.push_back(pc);
      }
      // The transfers (grid paths) and their joints with the sweeps, as curves where the free
      // space allows: the sweeps are already rounded inside (sweepVariants).
      // Kept only when the time model drives the whole path faster (each corner is judged on a
      // window of it).
      if (round_corners) {
        std::vector<Vec> round = done.path;
        std::vector<std::uint8_t> round_fill = done.fill;
        const CornerRoundingResult r = roundCorners(round, &round_fill, paths, options.limits);
        if (r.rounded > 0 && pathTime(round, options.limits) < pathTime(done.path, options.limits)) {
          done.path = std::move(round);
          done.fill = std::move(round_fill);
          for (PlanCell& pc : done.cells) {
            pc.first_vertex = r.new_index[pc.first_vertex];
            pc.last_vertex = r.new_index[pc.last_vertex];
          }
        }
      }
      assembly_s += cpuSince(tp);
      tp = threadCpuSeconds();
      done.fill_in_runs = fillInRounded(done.path, done.fill, done.covered_before);
      done.time = pathTime(done.path, options.limits);
      fill_s += cpuSince(tp);
      return done;
    };
    // Without the refinement of the transfers (it costs a search each): a ranking of the
    // decompositions by their completed plans; then the best two refined and completed again,
    // the fastest of all kept.
    std::vector<std::size_t> refined = order;
    if (rank_completed) {
      std::vector<std::pair<double, std::size_t>> ranked;
      for (std::size_t which : order) {
        Completed done = complete(which);
        ranked.emplace_back(done.time, which);
        if (done.time < winner.time) winner = std::move(done);
      }
      std::stable_sort(ranked.begin(), ranked.end());
      refined.clear();
      // The runner-up is refined only when its plan is close to the best one: a refinement
      // gained at most 4.5 % on the benchmark maps, so one further behind does not win.
      for (std::size_t i = 0; i < ranked.size() && i < 2; ++i) {
        if (i > 0 && options.refine_slack >= 0.0 && ranked[i].first > ranked[0].first * (1.0 + options.refine_slack)) break;
        refined.push_back(ranked[i].second);
      }
    }
    for (std::size_t which : refined) {
      const GtspResult unrefined = candidates[which]->tour;
      refine(*candidates[which]);
      Completed done = complete(which);
      if (done.time <= winner.time) winner = std::move(done);
      else candidates[which]->tour = unrefined;  // a plan kept may be the unrefined tour's
    }
    Candidate& chosen = *candidates[winner.candidate];
    tour_s += refine_s;
    plan.termination = time_limited ? "time limit" : chosen.tour.termination;
    plan.timings.emplace_back("decomposition", decompose_s);
    plan.timings.emplace_back("sweeps", sweeps_s);
    plan.timings.emplace_back("transfer costs", transfer_s);
    plan.timings.emplace_back("tour", tour_s);
    plan.timings.emplace_back("assembly", assembly_s);
    plan.timings.emplace_back("fill-in", fill_s);
    plan.decomposition = std::move(chosen.decomposition);
    plan.tour = chosen.tour;
    plan.sweep_candidates = chosen.nodes.sweeps.size();
    for (const auto& c : candidates) plan.sweeps_built += c->nodes.built, plan.sweep_directions_prescreened += c->nodes.prescreened;
    plan.decompositions_tried = candidates.size();
    plan.decompositions_completed = order.size();
    plan.cell_sweeps = std::move(winner.cells);
    plan.fill_in_runs = winner.fill_in_runs;
    plan.covered_before_fill_in = winner.covered_before;
    path = std::move(winner.path);
    fill = std::move(winner.fill);
  }

  t = threadCpuSeconds();
  if (reach_crop) {
    for (Vec& p : path) p += crop_offset;
    plan.decomposition.label = uncropLabels(plan.decomposition.label, reach_box, grid.width, grid.height);
  }
  // Fill-in and transfer vertices may sit on cell corners (lane ends clipping a corner): keep
  // those next to an obstacle off the grid lines so the written, rounded path lies in the cells
  // checked here.
  moveOffCellBoundaries(path, map_cs, map_cs.start && !map_cs.start_snapped ? 1 : 0);
  phase("off cell boundaries", t);

  t = threadCpuSeconds();
  // The path in the map frame as the CSV writes it, timed as written (asWrittenInCsv).
  plan.path.reserve(path.size());
  for (const Vec& p : path) {
    const Vec w = frame.toWorld(p);
    plan.path.emplace_back(asWrittenInCsv(w.x()), asWrittenInCsv(w.y()));
  }
  const PathTiming timing = timePath(plan.path, options.limits);
  Mask covered;
  const PathCheck check = checkPath(map_cs, path, &covered);
  plan.uncovered = classifyUncovered(map_cs, covered, map_cs.radius);
  phase("checks", t);
  plan.coverage_time_s = timing.total_time;
  plan.length_m = timing.length;
  plan.turns = timing.sharp_turns;
  plan.covered_fraction = check.covered_fraction;
  plan.collisions = check.collisions;
  plan.min_clearance_m = check.min_clearance_m;
  plan.t = timing.t;
  plan.speed = timing.v;
  plan.fill_in = fill;
  if (options.variant == PlannerVariant::NaiveLanes) plan.termination = "lanes";
  plan.tour_generations_given = options.tour_generations;
  plan.runtime_s = seconds(t_all);
  plan.cpu_s = threadCpuSeconds() - cpu_start;
  return plan;
}

}  // namespace
}  // namespace mapstation::planning
