#include "mapstation/refine/map_quality.hpp"

#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <Eigen/Eigenvalues>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <unordered_map>

#include "mapstation/geometry/rotation.hpp"

namespace mapstation::refine {
namespace {

constexpr std::int64_t kKeyOffset = std::int64_t{1} << 20;

std::uint64_t packKey(const Eigen::Vector3d& p, double cell, Eigen::Vector3i* index = nullptr) {
  std::uint64_t key = 0;
  for (int a = 0; a < 3; ++a) {
    const double c = std::floor(p[a] / cell);
    if (!(std::abs(c) < static_cast<double>(kKeyOffset - 1))) {
      throw std::invalid_argument("map quality: a point lies too far from the first scan for the grid");
    }
    if (index) (*index)[a] = static_cast<int>(c);
    key = (key << 21) | static_cast<std::uint64_t>(static_cast<std::int64_t>(c) + kKeyOffset);
  }
  return key;
}

std::uint64_t packIndex(const Eigen::Vector3i& i) {
  std::uint64_t key = 0;
  for (int a = 0; a < 3; ++a) key = (key << 21) | static_cast<std::uint64_t>(i[a] + kKeyOffset);
  return key;
}

// Points grouped by grid cell (compressed rows): cell c holds order[begin[c] .. begin[c + 1]).
struct Cells {
  std::unordered_map<std::uint64_t, std::uint32_t> index;  // key -> cell, numbered by first point
  std::vector<std::size_t> begin;
  std::vector<std::uint32_t> order;
};

// The map's points as float offsets from one origin (the first scan's position), and the grids
// anchored there too: half the memory of doubles (a 10-minute session has ~6·10^7 points), within
// micrometres of the double values for points within kilometres of the origin, and the same
// figures for a georeferenced session (UTM-sized coordinates) as for one near (0, 0, 0).
struct MapPoints {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3f> offsets;
  std::size_t size() const { return offsets.size(); }
  Eigen::Vector3d at(std::size_t i) const { return offsets[i].cast<double>(); }  // relative to origin
};

Cells groupByCell(const MapPoints& points, double cell) {
  Cells cells;
  std::vector<std::uint32_t> cell_of(points.size());
  std::vector<std::size_t> count;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto [it, added] = cells.index.emplace(packKey(points.at(i), cell), static_cast<std::uint32_t>(count.size()));
    if (added) count.push_back(0);
    cell_of[i] = it->second;
    ++count[it->second];
  }
  cells.begin.assign(count.size() + 1, 0);
  for (std::size_t c = 0; c < count.size(); ++c) cells.begin[c + 1] = cells.begin[c] + count[c];
  std::vector<std::size_t> fill(cells.begin.begin(), cells.begin.end() - 1);
  cells.order.resize(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) cells.order[fill[cell_of[i]]++] = static_cast<std::uint32_t>(i);
  return cells;
}

// Covariance from sums taken relative to `reference` (numerically safe for points far out).
struct Moments {
  std::size_t n = 0;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  Eigen::Matrix3d sum_sq = Eigen::Matrix3d::Zero();
  void add(const Eigen::Vector3d& d) {
    ++n;
    sum += d;
    sum_sq.noalias() += d * d.transpose();
  }
  Eigen::Matrix3d covariance() const {
    const Eigen::Vector3d mean = sum / static_cast<double>(n);
    return (sum_sq - static_cast<double>(n) * mean * mean.transpose()) / static_cast<double>(n - 1);
  }
};

}  // namespace

std::string MapQualityOptions::validate() const {
  if (!(std::isfinite(entropy_radius) && entropy_radius > 0.0)) return "entropy_radius must be > 0";
  if (min_entropy_neighbours < 4) return "min_entropy_neighbours must be at least 4";
  if (!(std::isfinite(bucket_size) && bucket_size > 0.0)) return "bucket_size must be > 0";
  if (min_points_per_plane < 4) return "min_points_per_plane must be at least 4";
  if (!(std::isfinite(planarity_ratio) && planarity_ratio > 0.0 && planarity_ratio <= 1.0)) {
    return "planarity_ratio must be in (0, 1]";
  }
  if (threads < 0) return "threads must be >= 0 (0 = all cores)";
  return {};
}

std::string MapQuality::summary() const {
  char line[240];
  std::snprintf(line, sizeof line,
                "MME %.4f over %zu points; plane thickness %.3g m^2 (sigma %.2f mm) over %zu planar of %zu buckets",
                mean_map_entropy, entropy_points, mean_plane_thickness, 1000.0 * mean_plane_sigma, planar_buckets,
                buckets);
  return line;
}

MapQuality measureMapQuality(const std::vector<std::vector<Eigen::Vector3d>>& scans,
                             const std::vector<geometry::Pose3>& poses, const MapQualityOptions& options) {
  if (const std::string problem = options.validate(); !problem.empty()) {
    throw std::invalid_argument("map quality option " + problem);
  }
  if (scans.size() != poses.size()) throw std::invalid_argument("map quality: scans and poses differ in number");
  const auto start = std::chrono::steady_clock::now();
  std::size_t total = 0;
  for (const auto& scan : scans) total += scan.size();
  if (total >= (std::size_t{1} << 32)) throw std::invalid_argument("map quality: more than 2^32 points");
  MapPoints map;
  if (!poses.empty()) map.origin = poses.front().translation();
  map.offsets.reserve(total);
  for (std::size_t s = 0; s < scans.size(); ++s) {
    for (const auto& p : scans[s]) map.offsets.push_back((poses[s] * p - map.origin).cast<float>());
  }
  MapQuality q;
  q.points = map.size();
  tbb::task_arena arena(options.threads > 0 ? options.threads : tbb::info::default_concurrency());

  // Plane thickness over the bucket grid.
  {
    const Cells cells = groupByCell(map, options.bucket_size);
    double thickness = 0.0, sigma = 0.0;
    for (std::size_t c = 0; c + 1 < cells.begin.size(); ++c) {
      const std::size_t b = cells.begin[c], e = cells.begin[c + 1];
      if (e - b < static_cast<std::size_t>(options.min_points_per_plane)) continue;
      ++q.buckets;
      Moments m;
      const Eigen::Vector3d ref = map.at(cells.order[b]);
      for (std::size_t k = b; k < e; ++k) m.add(map.at(cells.order[k]) - ref);
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(m.covariance(), Eigen::EigenvaluesOnly);
      const Eigen::Vector3d l = eig.eigenvalues();
      if (!(l[1] > 0.0) || l[0] > options.planarity_ratio * l[1]) continue;
      ++q.planar_buckets;
      thickness += std::max(l[0], 0.0);
      sigma += std::sqrt(std::max(l[0], 0.0));
    }
    if (q.planar_buckets) {
      q.mean_plane_thickness = thickness / q.planar_buckets;
      q.mean_plane_sigma = sigma / q.planar_buckets;
    }
  }

  // Mean map entropy over evenly spread query points, neighbours from the 27 surrounding cells.
  {
    const double r = options.entropy_radius, r2 = r * r;
    const Cells cells = groupByCell(map, r);
    const std::size_t stride =
        options.max_entropy_queries == 0 ? 1 : std::max<std::size_t>(1, (map.size() + options.max_entropy_queries - 1) / options.max_entropy_queries);
    const std::size_t queries = (map.size() + stride - 1) / stride;
    std::vector<double> entropy(queries, std::numeric_limits<double>::quiet_NaN());
    const double log_2pie = std::log(2.0 * M_PI * M_E);
    arena.execute([&] {
      tbb::parallel_for(std::size_t{0}, queries, [&](std::size_t qi) {
        const Eigen::Vector3d p = map.at(qi * stride);
        Eigen::Vector3i centre;
        packKey(p, r, &centre);
        Moments m;
        for (int dx = -1; dx <= 1; ++dx) {
          for (int dy = -1; dy <= 1; ++dy) {
            for (int dz = -1; dz <= 1; ++dz) {
              const auto it = cells.index.find(packIndex(centre + Eigen::Vector3i(dx, dy, dz)));
              if (it == cells.index.end()) continue;
              for (std::size_t k = cells.begin[it->second]; k < cells.begin[it->second + 1]; ++k) {
                const Eigen::Vector3d d = map.at(cells.order[k]) - p;
                if (d.squaredNorm() <= r2) m.add(d);
              }
            }
          }
        }
        if (m.n < static_cast<std::size_t>(options.min_entropy_neighbours)) return;
        const double det = m.covariance().determinant();
        if (det > 0.0 && std::isfinite(det)) entropy[qi] = 0.5 * (3.0 * log_2pie + std::log(det));
      });
    });
    double sum = 0.0;
    for (double h : entropy) {
      if (std::isnan(h)) continue;
      sum += h;
      ++q.entropy_points;
    }
    if (q.entropy_points) q.mean_map_entropy = sum / q.entropy_points;
  }
  q.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return q;
}

PoseChange poseChange(const std::vector<geometry::Pose3>& before, const std::vector<geometry::Pose3>& after) {
  if (before.size() != after.size()) throw std::invalid_argument("poseChange: pose lists differ in length");
  PoseChange c;
  for (std::size_t i = 0; i < before.size(); ++i) {
    const double t = (after[i].translation() - before[i].translation()).norm();
    const double r = geometry::rotationAngle(after[i].linear() * before[i].linear().transpose());
    c.mean_translation += t / before.size();
    c.mean_rotation += r / before.size();
    if (t > c.max_translation) {
      c.max_translation = t;
      c.max_translation_scan = i;
    }
    c.max_rotation = std::max(c.max_rotation, r);
  }
  return c;
}

}  // namespace mapstation::refine
