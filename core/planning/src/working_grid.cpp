#include "mapstation/planning/working_grid.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <limits>

#include "free_box.hpp"
#include "grid_distance.hpp"
#include "mapstation/planning/coverage_check.hpp"
#include "mapstation/planning/uncovered_area.hpp"

namespace mapstation::planning {

namespace {

double threadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// The same test buildConfigurationSpace makes (a float distance against a double threshold), so
// "in the configuration space" means here exactly what it means to the planner.
bool fits(float distance_cells, double radius, double resolution) {
  return distance_cells >= radius / resolution + kClearanceMarginCells;
}

// The nearest non-free map cell (or off-map position) to cell (x, y), by a search over the window
// its clearance allows; ties go to the first in raster order.
Eigen::Vector2i nearestObstacle(const ConfigurationSpace& cs, int x, int y) {
  const float clearance = cs.clearance[static_cast<std::size_t>(y) * cs.free.width + x];
  const int reach = static_cast<int>(std::ceil(clearance)) + 1;
  long best = std::numeric_limits<long>::max();
  Eigen::Vector2i out(x, y);
  for (int qy = y - reach; qy <= y + reach; ++qy) {
    for (int qx = x - reach; qx <= x + reach; ++qx) {
      const bool off = !cs.free.inside(qx, qy);
      if (!off && cs.free.on(qx, qy)) continue;
      // Off the map only the one-cell border counts (the configuration space's padding).
      if (off && (qx < -1 || qy < -1 || qx > cs.free.width || qy > cs.free.height)) continue;
      const long d = static_cast<long>(qx - x) * (qx - x) + static_cast<long>(qy - y) * (qy - y);
      if (d < best) best = d, out = {qx, qy};
    }
  }
  return out;
}

}  // namespace

int workingGridFactor(double map_resolution, double radius) {
  if (!(map_resolution > 0.0) || !(radius > 0.0)) return 1;
  const double k = std::ceil(radius / 8.0 / map_resolution - 1e-9);
  return static_cast<int>(std::clamp(k, 1.0, 64.0));
}

WorkingGrid buildWorkingGrid(const geometry::OccupancyGrid& map, const ConfigurationSpace& map_cs, double radius,
                             int factor) {
  const int k = std::max(1, factor), w = map.width, h = map.height;
  const int W = (w + k - 1) / k, H = (h + k - 1) / k;
  WorkingGrid wg;
  wg.factor = k;
  wg.grid = geometry::OccupancyGrid(W, H, map.resolution * k, geometry::Occupancy::Free);
  wg.grid.origin_x = map.origin_x, wg.grid.origin_y = map.origin_y, wg.grid.origin_yaw = map.origin_yaw;
  const std::size_t n = static_cast<std::size_t>(W) * H;
  // Per working cell: free unless the map cell at its centre is not; the smallest clearance (map
  // cells) of those under it, which says whether all of them lie in the map's configuration space.
  Mask free(W, H, 1);
  std::vector<float> min_clearance(n, std::numeric_limits<float>::infinity());
  for (int y = 0; y < H * k; ++y) {
    for (int x = 0; x < W * k; ++x) {
      const std::size_t c = static_cast<std::size_t>(y / k) * W + x / k;
      if (x >= w || y >= h) {  // a working cell reaching past the map's edge
        free.v[c] = 0;
        if (wg.grid.cells[c] == geometry::Occupancy::Free) wg.grid.cells[c] = geometry::Occupancy::Unknown;
        continue;
      }
      const std::size_t i = static_cast<std::size_t>(y) * w + x;
      min_clearance[c] = std::min(min_clearance[c], map_cs.clearance[i]);
      if (map_cs.free.v[i]) continue;
      // Only the map cell at the working cell's centre makes it an obstacle: the repair below
      // blocks whatever else the configuration space needs, and an obstacle of every working cell
      // with any non-free map cell under it would push the working configuration space half a
      // working cell farther from the walls than the map's (thin strips along the walls uncovered).
      if (x % k != k / 2 || y % k != k / 2) continue;
      free.v[c] = 0;
      if (map.cells[i] == geometry::Occupancy::Occupied) wg.grid.cells[c] = geometry::Occupancy::Occupied;
      else if (wg.grid.cells[c] == geometry::Occupancy::Free) wg.grid.cells[c] = geometry::Occupancy::Unknown;
    }
  }
  wg.obstacle_cells = n - free.count();
  const double res = map.resolution, wres = wg.grid.resolution;
  // The repair: a working cell in the working configuration space with a map cell under it outside
  // the map's gets a blocked working cell between it and that map cell's nearest obstacle, the first
  // one on the way that lies within the radius of it (so it leaves the configuration space, and
  // cells farther from that obstacle keep theirs). Blocking only shrinks the configuration space,
  // so no new offender appears; the loop checks that none is left.
  for (int round = 0; round < 8; ++round) {
    const DistanceField dist = exactDistance(free);
    std::vector<std::size_t> offenders;
    for (std::size_t c = 0; c < n; ++c) {
      if (free.v[c] && fits(dist.distance(c), radius, wres) && !fits(min_clearance[c], radius, res)) offenders.push_back(c);
    }
    if (offenders.empty()) break;
    for (std::size_t c : offenders) {
      const int cx = static_cast<int>(c % W), cy = static_cast<int>(c / W);
      if (round > 0) {  // should not happen (see above); block the cell itself, still conservative
        free.v[c] = 0;
        wg.grid.cells[c] = geometry::Occupancy::Unknown;
        ++wg.repaired_cells;
        continue;
      }
      // The map cell under it with the least clearance (first in raster order).
      int fx = cx * k, fy = cy * k;
      for (int y = cy * k; y < (cy + 1) * k; ++y)
        for (int x = cx * k; x < (cx + 1) * k; ++x)
          if (map_cs.clearance[static_cast<std::size_t>(y) * w + x] < map_cs.clearance[static_cast<std::size_t>(fy) * w + fx])
            fx = x, fy = y;
      const Eigen::Vector2i q = nearestObstacle(map_cs, fx, fy);
      // From that obstacle's centre towards the working cell's centre (in map cells).
      const Eigen::Vector2d from(q.x() + 0.5, q.y() + 0.5), to((cx + 0.5) * k, (cy + 0.5) * k);
      const double len = (to - from).norm();
      const int steps = std::max(1, static_cast<int>(std::ceil(len / 0.25)));
      std::size_t block = c;
      for (int s = 0; s <= steps; ++s) {
        const Eigen::Vector2d z = from + (to - from) * (static_cast<double>(s) / steps);
        const int zx = static_cast<int>(std::floor(z.x() / k)), zy = static_cast<int>(std::floor(z.y() / k));
        if (zx < 0 || zy < 0 || zx >= W || zy >= H) continue;
        const std::size_t zc = static_cast<std::size_t>(zy) * W + zx;
        if (zc == c) break;
        const int dx = zx - cx, dy = zy - cy;
        if (!fits(std::sqrt(static_cast<float>(dx * dx + dy * dy)), radius, wres)) {
          block = zc;  // blocked already (for an earlier offender): nothing more to do
          break;
        }
      }
      if (!free.v[block]) continue;
      free.v[block] = 0;
      wg.grid.cells[block] = geometry::Occupancy::Unknown;
      ++wg.repaired_cells;
    }
  }
  return wg;
}


std::optional<CoveragePlan> planOnWorkingGrid(const geometry::OccupancyGrid& map, const std::vector<std::uint8_t>& nogo,
                                              const CoveragePlanOptions& options) {
  if (!options.working_grid || !options.validate().empty()) return std::nullopt;
  const int k = workingGridFactor(map.resolution, options.radius);
  const auto wall_start = std::chrono::steady_clock::now();
  const double cpu_start = threadCpuSeconds();
  // Cropped to the free cells' bounding box: every cell outside it is an obstacle, as the grid's
  // outside is, so the configuration space, its components (in the same raster order) and the
  // uncovered area are the same cell for cell; the phases that scan the whole grid (distance
  // transforms, decompositions, coverage masks) scan only the box. Only when it saves a tenth.
  GridBox box = freeBox(map, nogo);
  if (k <= 1) return std::nullopt;
  const bool crop = static_cast<double>(box.w) * box.h <= 0.9 * static_cast<double>(map.width) * map.height;
  if (!crop) box = {0, 0, map.width, map.height};
  // On multiples of the working cell, so the working grid's cells are those of the whole map's.
  if (crop) {
    const int x1 = std::min(map.width, (box.x0 + box.w + k - 1) / k * k);
    const int y1 = std::min(map.height, (box.y0 + box.h + k - 1) / k * k);
    box.x0 -= box.x0 % k, box.y0 -= box.y0 % k;
    box.w = x1 - box.x0, box.h = y1 - box.y0;
  }
  const double c = std::cos(map.origin_yaw), s = std::sin(map.origin_yaw);
  const auto toLocal = [&](const Eigen::Vector2d& p) {  // map frame -> metres from the map's cell (0, 0)
    const Eigen::Vector2d d = p - Eigen::Vector2d(map.origin_x, map.origin_y);
    return Eigen::Vector2d(c * d.x() + s * d.y(), -s * d.x() + c * d.y());
  };
  if (options.start && crop) {
    // A start outside the box is on no free cell: planned on the map, which says why it refuses.
    const Eigen::Vector2d l = toLocal(*options.start) / map.resolution;
    if (!box.contains(l.x(), l.y())) return std::nullopt;
  }
  geometry::OccupancyGrid cropped;
  std::vector<std::uint8_t> cropped_nogo;
  if (crop) {
    cropped = cropGrid(map, box);
    cropped_nogo = cropMask(nogo, map.width, box);
  }
  const geometry::OccupancyGrid& fine = crop ? cropped : map;
  const std::vector<std::uint8_t>& fine_nogo = crop ? cropped_nogo : nogo;

  CoveragePlanOptions inner = options;
  inner.working_grid = false;
  CoveragePlan plan;
  // The decomposition's labels from the planning grid's cells to the map's (drawn over the map).
  const auto labelsOnMap = [&](int planned_width) {
    if (plan.decomposition.label.empty()) return;
    std::vector<int> label(static_cast<std::size_t>(map.width) * map.height, -1);
    std::fill(plan.decomposition.cell_size.begin(), plan.decomposition.cell_size.end(), 0);
    for (int y = 0; y < box.h; ++y) {
      for (int x = 0; x < box.w; ++x) {
        const int l = plan.decomposition.label[static_cast<std::size_t>((y + box.y0) / k) * planned_width + (x + box.x0) / k];
        label[static_cast<std::size_t>(y + box.y0) * map.width + x + box.x0] = l;
        if (l >= 0 && static_cast<std::size_t>(l) < plan.decomposition.cell_size.size()) ++plan.decomposition.cell_size[l];
      }
    }
    plan.decomposition.label = std::move(label);
  };
  const auto onMap = [&] {
    plan.width = map.width, plan.height = map.height, plan.resolution = map.resolution;
    plan.origin_x = map.origin_x, plan.origin_y = map.origin_y, plan.origin_yaw = map.origin_yaw;
    plan.cpu_s = threadCpuSeconds() - cpu_start;
    plan.runtime_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  };
  // The map's own configuration space (cropped): the judge, and the errors a map that cannot be
  // planned on gets (the same as without a working grid).
  const auto toFine = [&](const Eigen::Vector2d& p) {
    return Eigen::Vector2d(toLocal(p) - Eigen::Vector2d(box.x0, box.y0) * map.resolution);
  };
  std::optional<Eigen::Vector2d> start_local;
  if (options.start) start_local = toFine(*options.start);
  const ConfigurationSpace cs = buildConfigurationSpace(fine, fine_nogo, options.radius, start_local);
  WorkingGrid wg = buildWorkingGrid(fine, cs, options.radius, k);
  if (crop) {
    // Planned on the working grid of the whole map: outside the box every working cell is an
    // obstacle, as it is there, and the box lies on working cells, so the grid is that of the
    // uncropped map cell for cell and the plan the same to the last bit.
    geometry::OccupancyGrid whole((map.width + k - 1) / k, (map.height + k - 1) / k, wg.grid.resolution,
                                  geometry::Occupancy::Unknown);
    whole.origin_x = map.origin_x, whole.origin_y = map.origin_y, whole.origin_yaw = map.origin_yaw;
    for (int y = 0; y < wg.grid.height; ++y)
      for (int x = 0; x < wg.grid.width; ++x) whole.at(x + box.x0 / k, y + box.y0 / k) = wg.grid.at(x, y);
    wg.grid = std::move(whole);
  }
  const double working_grid_s = threadCpuSeconds() - cpu_start;
  // The checker counts a cell covered within the radius plus half a cell of a marked cell: half a
  // working cell on the working grid, half a map cell on the map. Lanes the working grid spaces by
  // its own count leave thin strips between them on the map (sim_nav2_warehouse: 98.6 % covered).
  // The lanes close up by two thirds of that difference, (R - r) / 3 per pair of neighbours:
  // sim_nav2_warehouse 99.2 % in 3745 s (the map itself: 3857 s); by half of it 99.1 % in 3674 s,
  // by all of it 99.8 % in 4051 s (0.85 of the naive lanes: too slow).
  inner.overlap = std::min(0.9, options.overlap + (wg.grid.resolution - map.resolution) / (3.0 * options.radius));
  try {
    plan = planCoverage(wg.grid, {}, inner);
  } catch (const PlanningError&) {
    return std::nullopt;  // e.g. a start in a doorway the conservative grid closed: plan on the map
  }

  const double judge_start = threadCpuSeconds();
  std::vector<Eigen::Vector2d> local;
  local.reserve(plan.path.size());
  for (const Eigen::Vector2d& p : plan.path) local.push_back(toFine(p));
  Mask covered;
  const PathCheck check = checkPath(cs, local, &covered);
  if (check.collisions > 0) return std::nullopt;
  // The working grid's coarser count can leave thin strips on the map (a hall placed an odd number
  // of map cells off the working cells: 98.7 %). Under the 99 % that issue 21 asks for, the map
  // itself is planned: slower, never less covered for the speed.
  if (check.covered_fraction < options.working_grid_coverage_floor) return std::nullopt;
  plan.uncovered = classifyUncovered(cs, covered, cs.radius);
  plan.covered_fraction = check.covered_fraction;
  plan.collisions = check.collisions;
  plan.min_clearance_m = check.min_clearance_m;
  const double cell_area = map.resolution * map.resolution;
  plan.free_area_m2 = cs.free.count() * cell_area;
  plan.cspace_area_m2 = cs.cspace_cells * cell_area;
  plan.reachable_area_m2 = cs.reachable_cells * cell_area;
  labelsOnMap(wg.grid.width);
  plan.working_resolution = wg.grid.resolution;
  plan.timings.insert(plan.timings.begin(), {"working grid", working_grid_s});
  plan.timings.emplace_back("checks on the map", threadCpuSeconds() - judge_start);
  onMap();
  return plan;
}

}  // namespace mapstation::planning
