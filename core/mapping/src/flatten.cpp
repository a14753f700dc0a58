#include "mapstation/mapping/flatten.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "floor_growth.hpp"
#include "mapstation/geometry/sweep_deskew.hpp"
#include "ray_marking.hpp"
#include "voxel_store.hpp"

namespace mapstation::mapping {

using detail::VoxelRecord;
using geometry::Occupancy;
using Clock = std::chrono::steady_clock;

namespace {

// Poses at this many instants per scan stand in for a pose per point: at 1 m/s and 0.1 s per
// scan the placement error is below 2 mm, and it saves an SE(3) exponential per point.
constexpr int kDeskewSteps = 32;

double seconds(Clock::time_point since) { return std::chrono::duration<double>(Clock::now() - since).count(); }

}  // namespace

struct Flattener::State {
  FlattenOptions o;
  double ax = 0.0, ay = 0.0;  // world x, y of the area's lower-left corner
  int w = 0, h = 0;           // area size in grid cells
  detail::VoxelStore store;
  // Rays are kept (one per coarse voxel per scan) and traced in finish(), once the floor and
  // the obstacles are known: only then can a ray tell "passed just above the floor" from
  // "passed under a car body it could not see the top of".
  struct StoredRay {
    float x, y, z;  // end point: x, y in cell units, z in metres
    std::uint32_t origin;  // index into origins
  };
  std::vector<StoredRay> rays;
  std::vector<Eigen::Vector3d> origins;  // world
  std::size_t scans = 0, points_used = 0, out_of_range = 0;
  double seconds_accumulate = 0.0;
  std::vector<VoxelRecord> scan_records;  // reused per scan
  std::vector<std::pair<std::uint64_t, std::uint32_t>> ray_keys;
};

Flattener::Flattener(const FlattenOptions& options, const Eigen::AlignedBox2d& area) : state_(new State) {
  if (const std::string problem = options.validate(); !problem.empty()) {
    throw std::invalid_argument("flatten options: " + problem);
  }
  if (area.isEmpty() || !area.min().allFinite() || !area.max().allFinite()) {
    throw std::invalid_argument("flatten: the area to map is empty or not finite");
  }
  State& s = *state_;
  s.o = options;
  s.ax = area.min().x();
  s.ay = area.min().y();
  const double wd = std::ceil(area.sizes().x() / options.resolution);
  const double hd = std::ceil(area.sizes().y() / options.resolution);
  // The area grid holds a few bytes per cell: refuse sizes that cannot be meant.
  if (wd * hd > 4e8) {
    throw std::invalid_argument("flatten: the area (" + std::to_string(area.sizes().x()) + " x " +
                                std::to_string(area.sizes().y()) + " m) at resolution " +
                                std::to_string(options.resolution) + " m exceeds 400 million cells");
  }
  s.w = std::max(1, static_cast<int>(wd));
  s.h = std::max(1, static_cast<int>(hd));
}

Flattener::~Flattener() = default;

Eigen::AlignedBox2d Flattener::areaFor(const std::vector<geometry::Pose3>& poses, const FlattenOptions& options) {
  Eigen::AlignedBox2d box;
  for (const auto& pose : poses) box.extend(pose.translation().head<2>());
  if (box.isEmpty()) return box;
  return Eigen::AlignedBox2d(box.min() - Eigen::Vector2d::Constant(options.max_range),
                             box.max() + Eigen::Vector2d::Constant(options.max_range));
}

void Flattener::addScan(const FlattenScan& scan) {
  State& s = *state_;
  if (!scan.points) throw std::invalid_argument("flatten: a scan without points");
  const auto start = Clock::now();
  const std::vector<Eigen::Vector3d>& pts = *scan.points;
  const bool deskew = s.o.deskew && scan.fraction.size() == pts.size();
  // Constant velocity over the scan (geometry/sweep_deskew.hpp).
  const std::vector<geometry::Pose3> poses =
      deskew ? geometry::sweepPoseSamples(scan.pose_begin, scan.pose_end, kDeskewSteps) : std::vector<geometry::Pose3>{};
  const double res = s.o.resolution;
  s.scan_records.clear();
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const Eigen::Vector3d& x = pts[i];
    const double range = x.norm();
    if (!(range >= s.o.min_range && range <= s.o.max_range)) {
      ++s.out_of_range;
      continue;
    }
    const geometry::Pose3* pose = &scan.pose_end;
    if (deskew && std::isfinite(scan.fraction[i])) {
      pose = &poses[geometry::sweepSampleIndex(scan.fraction[i], kDeskewSteps)];
    }
    const Eigen::Vector3d p = *pose * x;
    const double gx = (p.x() - s.ax) / res, gy = (p.y() - s.ay) / res;
    if (!(gx >= 0.0 && gy >= 0.0 && gx < s.w && gy < s.h)) {
      ++s.out_of_range;
      continue;
    }
    const std::uint64_t cell = static_cast<std::uint64_t>(gy) * s.w + static_cast<std::uint64_t>(gx);
    const auto level = static_cast<std::int64_t>(std::floor(p.z() / res));
    s.scan_records.push_back({detail::voxelKey(cell, level), 1, std::llround(p.z() * 1e6)});
    ++s.points_used;
  }
  detail::sortAndMerge(s.scan_records);
  s.store.add(s.scan_records);

  if (s.o.trace_rays) {
    // One ray per coarse voxel of this scan, to the mean point of its first fine voxel.
    const int k = s.o.ray_voxel_cells;
    const std::uint64_t cw = static_cast<std::uint64_t>((s.w + k - 1) / k);
    s.ray_keys.clear();
    for (std::uint32_t i = 0; i < s.scan_records.size(); ++i) {
      const std::uint64_t cell = detail::cellOfKey(s.scan_records[i].key);
      const std::uint64_t cx = (cell % s.w) / k, cy = (cell / s.w) / k;
      const std::int64_t level = detail::levelOfKey(s.scan_records[i].key);
      const std::int64_t coarse_level = level >= 0 ? level / k : -((-level + k - 1) / k);
      s.ray_keys.emplace_back(detail::voxelKey(cy * cw + cx, coarse_level), i);
    }
    std::sort(s.ray_keys.begin(), s.ray_keys.end());
    for (std::size_t j = 0; j < s.ray_keys.size(); ++j) {
      if (j > 0 && s.ray_keys[j].first == s.ray_keys[j - 1].first) continue;
      const VoxelRecord& r = s.scan_records[s.ray_keys[j].second];
      const std::uint64_t cell = detail::cellOfKey(r.key);
      s.rays.push_back({static_cast<float>(cell % s.w) + 0.5f, static_cast<float>(cell / s.w) + 0.5f,
                        static_cast<float>(r.meanZ()), static_cast<std::uint32_t>(s.origins.size())});
    }
  }
  s.origins.push_back(scan.pose_end.translation());
  ++s.scans;
  s.seconds_accumulate += seconds(start);
}

FlattenResult Flattener::finish() {
  State& s = *state_;
  const auto start = Clock::now();
  FlattenResult result;
  result.scans = s.scans;
  result.points_used = s.points_used;
  result.points_out_of_range = s.out_of_range;
  result.seconds_accumulate = s.seconds_accumulate;
  result.rays = s.rays.size();
  const std::vector<VoxelRecord>& records = s.store.records();
  result.voxels = records.size();

  // Floor levels per floor cell: the voxels of its k x k columns merged by height level.
  const int k = std::max(1, static_cast<int>(std::lround(s.o.floor_cell / s.o.resolution)));
  result.floor_cell = k * s.o.resolution;
  detail::FloorLevels fl;
  fl.width = (s.w + k - 1) / k;
  fl.height = (s.h + k - 1) / k;
  {
    std::vector<VoxelRecord> by_floor_cell;
    by_floor_cell.reserve(records.size());
    for (const VoxelRecord& r : records) {
      const std::uint64_t cell = detail::cellOfKey(r.key);
      const std::uint64_t fc = ((cell / s.w) / k) * fl.width + (cell % s.w) / k;
      by_floor_cell.push_back({detail::voxelKey(fc, detail::levelOfKey(r.key)), r.count, r.z_sum_um});
    }
    detail::sortAndMerge(by_floor_cell);
    fl.offsets.assign(static_cast<std::size_t>(fl.width) * fl.height + 1, 0);
    fl.levels.reserve(by_floor_cell.size());
    for (const VoxelRecord& r : by_floor_cell) {
      ++fl.offsets[detail::cellOfKey(r.key) + 1];
      fl.levels.push_back({static_cast<float>(r.meanZ()), r.count});
    }
    for (std::size_t c = 1; c < fl.offsets.size(); ++c) fl.offsets[c] += fl.offsets[c - 1];
  }

  std::vector<detail::FloorSeed> seeds;
  for (const Eigen::Vector3d& o : s.origins) {
    const int gx = static_cast<int>(std::floor((o.x() - s.ax) / s.o.resolution));
    const int gy = static_cast<int>(std::floor((o.y() - s.ay) / s.o.resolution));
    if (gx < 0 || gy < 0 || gx >= s.w || gy >= s.h) continue;
    seeds.push_back({gx / k, gy / k, o.z()});
  }
  detail::FloorGrowthOptions growth;
  growth.max_step = result.floor_cell * std::tan(s.o.max_floor_slope_deg * M_PI / 180.0) + s.o.floor_step_tolerance;
  growth.min_points = static_cast<std::uint32_t>(s.o.min_floor_points);
  growth.seed_search_cells = std::max(1, static_cast<int>(std::ceil(1.0 / result.floor_cell)));
  const detail::FloorField field = detail::growFloor(fl, seeds, growth);
  result.floor_cells_grown = field.grown;
  result.floor_cells_inherited = field.inherited;
  if (field.seeds == 0) {
    result.message = s.scans == 0 ? "no scans to flatten"
                                  : "no floor found below any of the " + std::to_string(s.scans) +
                                        " scan origins (looked 0.2-3 m below each sensor within 1 m)";
    result.seconds_classify = seconds(start);
    return result;
  }

  // Classify every cell of the area, then crop to what was observed.
  std::vector<Occupancy> cells(static_cast<std::size_t>(s.w) * s.h, Occupancy::Unknown);
  const auto floorAt = [&](std::uint64_t cell) {
    const std::uint64_t fc = ((cell / s.w) / k) * fl.width + (cell % s.w) / k;
    return field.height[fc];
  };
  // Per cell: floor seen (points within floor_tolerance), and for occupied cells the lowest
  // obstacle point (absolute height), under which a ray can pass unseen.
  std::vector<std::uint8_t> floor_seen(cells.size(), 0);
  // -inf where not occupied, so "the ray passed below the bottom" can only hold at obstacles.
  std::vector<float> obstacle_bottom(cells.size(), -std::numeric_limits<float>::infinity());
  for (std::size_t i = 0; i < records.size();) {
    const std::uint64_t cell = detail::cellOfKey(records[i].key);
    const double floor = floorAt(cell);
    std::uint64_t band = 0, floor_points = 0;
    double bottom = std::numeric_limits<double>::infinity();
    for (; i < records.size() && detail::cellOfKey(records[i].key) == cell; ++i) {
      const double z = records[i].meanZ(), above = z - floor;
      if (above >= s.o.min_height && above <= s.o.max_height) {
        band += records[i].count;
        bottom = std::min(bottom, z);
      }
      if (std::abs(above) <= s.o.floor_tolerance) floor_points += records[i].count;
    }
    if (band >= static_cast<std::uint64_t>(s.o.min_obstacle_points)) {
      cells[cell] = Occupancy::Occupied;
      obstacle_bottom[cell] = static_cast<float>(bottom);
    } else if (floor_points > 0) {
      floor_seen[cell] = 1;
    }
  }
  if (s.o.trace_rays) {
    // Each ray, from its origin on: a cell it crosses just above the floor has nothing
    // standing in it (ray_max_height; a higher ray may pass over a low obstacle). Once it has
    // passed under an obstacle's lowest point (the gap under a car body) it is in that
    // obstacle's shadow: what it crosses or reaches after that may lie under the unseen rest
    // of the obstacle, so it proves nothing, and floor it reaches is marked shadowed.
    // Bits per cell: kClear = a clear ray ended on its floor or crossed it low, kShadow = a
    // shadowed ray ended on its floor. Rays are independent and the bits only get set, so
    // they are walked in parallel (TBB) with atomic ORs: the result is the same for any order.
    constexpr std::uint8_t kClear = 1, kShadow = 2;
    std::vector<std::atomic<std::uint8_t>> ray_bits(cells.size());
    for (auto& b : ray_bits) b.store(0, std::memory_order_relaxed);
    const int kr = s.o.ray_voxel_cells;
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, s.rays.size(), 4096), [&](const tbb::blocked_range<std::size_t>& range) {
      for (std::size_t r = range.begin(); r != range.end(); ++r) {
        const State::StoredRay& ray = s.rays[r];
        const Eigen::Vector3d& o = s.origins[ray.origin];
        const Eigen::Vector3d origin((o.x() - s.ax) / s.o.resolution, (o.y() - s.ay) / s.o.resolution, o.z());
        bool shadowed = false;
        detail::walkRay(s.w, s.h, origin, Eigen::Vector3d(ray.x, ray.y, ray.z), [&](std::size_t c, double z) {
          if (z < obstacle_bottom[c]) {
            shadowed = true;
            return false;
          }
          const double floor = floorAt(c);
          if (z <= floor + s.o.ray_max_height && z >= floor - s.o.min_height) {
            ray_bits[c].fetch_or(kClear, std::memory_order_relaxed);
          }
          return true;
        });
        // A ray that ended on the floor marks the end point's block of fine cells (rays were
        // de-duplicated on kr x kr cells) as floor seen clearly, or through a shadow.
        const int ex = static_cast<int>(ray.x), ey = static_cast<int>(ray.y);
        if (std::abs(ray.z - floorAt(static_cast<std::size_t>(ey) * s.w + ex)) > s.o.floor_tolerance) continue;
        const int bx = ex - ex % kr, by = ey - ey % kr;
        for (int y = by; y < std::min(s.h, by + kr); ++y) {
          for (int x = bx; x < std::min(s.w, bx + kr); ++x) {
            ray_bits[static_cast<std::size_t>(y) * s.w + x].fetch_or(shadowed ? kShadow : kClear, std::memory_order_relaxed);
          }
        }
      }
    });
    for (std::size_t c = 0; c < cells.size(); ++c) {
      if (cells[c] != Occupancy::Unknown) continue;
      // Floor seen counts unless every ray reaching the cell came through a shadow.
      const std::uint8_t bits = ray_bits[c].load(std::memory_order_relaxed);
      if ((bits & kClear) || (floor_seen[c] && !(bits & kShadow))) cells[c] = Occupancy::Free;
    }
  } else {
    for (std::size_t c = 0; c < cells.size(); ++c) {
      if (floor_seen[c]) cells[c] = Occupancy::Free;
    }
  }

  int x0 = s.w, y0 = s.h, x1 = -1, y1 = -1;
  for (int y = 0; y < s.h; ++y) {
    for (int x = 0; x < s.w; ++x) {
      if (cells[static_cast<std::size_t>(y) * s.w + x] == Occupancy::Unknown) continue;
      x0 = std::min(x0, x);
      x1 = std::max(x1, x);
      y0 = std::min(y0, y);
      y1 = std::max(y1, y);
    }
  }
  if (x1 < 0) {
    result.message = "nothing observed: no cell is free or occupied";
    result.seconds_classify = seconds(start);
    return result;
  }
  x0 = std::max(0, x0 - s.o.margin_cells);
  y0 = std::max(0, y0 - s.o.margin_cells);
  x1 = std::min(s.w - 1, x1 + s.o.margin_cells);
  y1 = std::min(s.h - 1, y1 + s.o.margin_cells);
  geometry::OccupancyGrid grid(x1 - x0 + 1, y1 - y0 + 1, s.o.resolution);
  grid.origin_x = s.ax + x0 * s.o.resolution;
  grid.origin_y = s.ay + y0 * s.o.resolution;
  result.floor.resize(grid.cells.size());
  for (int y = 0; y < grid.height; ++y) {
    for (int x = 0; x < grid.width; ++x) {
      const std::size_t c = static_cast<std::size_t>(y + y0) * s.w + (x + x0);
      grid.at(x, y) = cells[c];
      result.floor[static_cast<std::size_t>(y) * grid.width + x] = floorAt(c);
    }
  }
  result.grid = std::move(grid);
  result.occupied = result.grid.count(Occupancy::Occupied);
  result.free = result.grid.count(Occupancy::Free);
  result.unknown = result.grid.count(Occupancy::Unknown);
  result.converged = true;
  result.message = "ok";
  result.seconds_classify = seconds(start);
  return result;
}

std::string FlattenResult::summary() const {
  if (!converged) return "flatten failed: " + message;
  char text[320];
  std::snprintf(text, sizeof text,
                "%d x %d cells at %.3g m: %.1f m2 free, %zu occupied, %zu unknown cells; %zu scans, %zu points, "
                "%zu voxels, %zu rays; %.2f s accumulate + %.2f s classify",
                grid.width, grid.height, grid.resolution, freeArea(), occupied, unknown, scans, points_used, voxels,
                rays, seconds_accumulate, seconds_classify);
  return text;
}

}  // namespace mapstation::mapping
