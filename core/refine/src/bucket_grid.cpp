#include "mapstation/refine/bucket_grid.hpp"

#include <tbb/parallel_for.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <stdexcept>
#include <string>
#include <unordered_map>

namespace mapstation::refine {
namespace {

// Partition keys are packed into 64 bits, 21 bits per axis: +-2^20 partitions of 5 m is
// +-5000 km, far beyond any map.
constexpr std::int64_t kKeyOffset = std::int64_t{1} << 20;

std::int64_t floorDiv(std::int64_t a, std::int64_t b) {
  const std::int64_t q = a / b;
  return (a % b != 0 && (a < 0) != (b < 0)) ? q - 1 : q;
}

struct Cell {
  Eigen::Vector3i bucket;     // bucket index inside its partition, each in [0, m)
  std::uint64_t partition;    // packed partition key
};

Cell cellOf(const Eigen::Vector3d& p, double bucket_size, std::int64_t m) {
  Cell c;
  std::uint64_t key = 0;
  for (int a = 0; a < 3; ++a) {
    const double scaled = std::floor(p[a] / bucket_size);
    if (!(std::abs(scaled) < 1e15)) throw std::invalid_argument("a point is too far out for the bucket grid");
    const auto b = static_cast<std::int64_t>(scaled);
    const std::int64_t part = floorDiv(b, m);
    if (part <= -kKeyOffset || part >= kKeyOffset) {
      throw std::invalid_argument("a point lies more than " + std::to_string(kKeyOffset) +
                                  " partitions from the origin");
    }
    c.bucket[a] = static_cast<int>(b - part * m);
    key = (key << 21) | static_cast<std::uint64_t>(part + kKeyOffset);
  }
  c.partition = key;
  return c;
}

struct Sums {
  std::uint32_t count = 0;
  std::uint32_t first_scan = 0;
  std::uint32_t scans = 0;  // 1, or 2 for "two or more"
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();       // of (p - reference)
  Eigen::Matrix3d sum_sq = Eigen::Matrix3d::Zero();
  Eigen::Vector3d reference = Eigen::Vector3d::Zero();  // first point, for numerical stability
};

struct PartitionOutput {
  std::vector<BucketGaussian> gaussians;
  std::vector<std::int32_t> local;  // per ref: index into gaussians or -1
  std::size_t occupied = 0;
};

}  // namespace

bool regularizedInformation(const Eigen::Matrix3d& covariance, double eigenvalue_ratio, double min_variance,
                            Eigen::Matrix3d& information) {
  if (!covariance.allFinite()) return false;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(covariance);
  if (eig.info() != Eigen::Success) return false;
  const Eigen::Vector3d values = eig.eigenvalues();  // ascending
  if (!(values[2] > 0.0)) return false;
  const double floor = std::max(eigenvalue_ratio * values[2], min_variance);
  if (!(floor > 0.0)) return false;
  Eigen::Vector3d inverse;
  for (int i = 0; i < 3; ++i) inverse[i] = 1.0 / std::max(values[i], floor);
  information = eig.eigenvectors() * inverse.asDiagonal() * eig.eigenvectors().transpose();
  return information.allFinite();
}

namespace {

// `world(s, k)`: point k of scan s in the world frame; `size(s)`: the points of scan s.
template <typename World, typename Size>
BucketGrid buildBucketGridOf(std::size_t n_scans, World world, Size size, const RefineOptions& options) {
  const double bs = options.bucket_size;
  const auto m = std::max<std::int64_t>(1, std::llround(options.partition_size / bs));

  // 1. The partition of every point (parallel over scans), then the points of each partition in
  //    scan order (serial, in a fixed order, so partition numbers are reproducible).
  std::vector<std::vector<std::uint64_t>> keys(n_scans);
  tbb::parallel_for(std::size_t{0}, n_scans, [&](std::size_t s) {
    keys[s].resize(size(s));
    for (std::size_t k = 0; k < keys[s].size(); ++k) keys[s][k] = cellOf(world(s, k), bs, m).partition;
  });
  std::unordered_map<std::uint64_t, std::uint32_t> partition_of;
  std::vector<std::vector<std::uint64_t>> refs;  // (scan << 32) | point
  for (std::size_t s = 0; s < n_scans; ++s) {
    std::uint64_t last_key = 0;
    std::uint32_t last = 0;
    bool have_last = false;
    for (std::size_t k = 0; k < keys[s].size(); ++k) {
      const std::uint64_t key = keys[s][k];
      if (!have_last || key != last_key) {
        const auto [it, added] = partition_of.emplace(key, static_cast<std::uint32_t>(refs.size()));
        if (added) refs.emplace_back();
        last = it->second;
        last_key = key;
        have_last = true;
      }
      refs[last].push_back((static_cast<std::uint64_t>(s) << 32) | k);
    }
    std::vector<std::uint64_t>().swap(keys[s]);
  }

  // 2. Buckets of each partition (parallel over partitions): sums, then Gaussians.
  std::vector<PartitionOutput> out(refs.size());
  const std::size_t cells = static_cast<std::size_t>(m * m * m);
  tbb::parallel_for(std::size_t{0}, refs.size(), [&](std::size_t part) {
    std::vector<std::int32_t> slot(cells, -1);
    std::vector<Sums> sums;
    std::vector<std::int32_t> bucket_of(refs[part].size());
    for (std::size_t r = 0; r < refs[part].size(); ++r) {
      const auto s = static_cast<std::uint32_t>(refs[part][r] >> 32);
      const Eigen::Vector3d p = world(s, refs[part][r] & 0xffffffffu);
      const Cell c = cellOf(p, bs, m);
      const std::size_t cell = (static_cast<std::size_t>(c.bucket[0]) * m + c.bucket[1]) * m + c.bucket[2];
      if (slot[cell] < 0) {
        slot[cell] = static_cast<std::int32_t>(sums.size());
        sums.emplace_back();
        sums.back().first_scan = s;
        sums.back().scans = 1;
        sums.back().reference = p;
      }
      Sums& b = sums[slot[cell]];
      const Eigen::Vector3d d = p - b.reference;
      ++b.count;
      b.sum += d;
      b.sum_sq.noalias() += d * d.transpose();
      if (s != b.first_scan) b.scans = 2;
      bucket_of[r] = slot[cell];
    }
    PartitionOutput& o = out[part];
    o.occupied = sums.size();
    std::vector<std::int32_t> gaussian_of(sums.size(), -1);
    for (std::size_t b = 0; b < sums.size(); ++b) {
      const Sums& S = sums[b];
      if (S.count < static_cast<std::uint32_t>(options.min_points_per_bucket) ||
          S.scans < static_cast<std::uint32_t>(std::min(options.min_scans_per_bucket, 2))) {
        continue;
      }
      const double n = S.count;
      const Eigen::Vector3d mean_d = S.sum / n;
      const Eigen::Matrix3d covariance = (S.sum_sq - n * mean_d * mean_d.transpose()) / (n - 1.0);
      BucketGaussian g;
      if (!regularizedInformation(covariance, options.eigenvalue_ratio, options.min_variance, g.information)) continue;
      g.mean = S.reference + mean_d;
      g.points = S.count;
      g.scans = S.scans;
      gaussian_of[b] = static_cast<std::int32_t>(o.gaussians.size());
      o.gaussians.push_back(g);
    }
    o.local.resize(refs[part].size());
    for (std::size_t r = 0; r < refs[part].size(); ++r) o.local[r] = gaussian_of[bucket_of[r]];
  });

  // 3. One global numbering, partitions in order.
  BucketGrid grid;
  grid.partitions = refs.size();
  grid.assignment.resize(n_scans);
  for (std::size_t s = 0; s < n_scans; ++s) grid.assignment[s].assign(size(s), -1);
  std::vector<std::size_t> offset(out.size() + 1, 0);
  for (std::size_t p = 0; p < out.size(); ++p) {
    offset[p + 1] = offset[p] + out[p].gaussians.size();
    grid.occupied_buckets += out[p].occupied;
  }
  grid.gaussians.reserve(offset.back());
  for (auto& o : out) grid.gaussians.insert(grid.gaussians.end(), o.gaussians.begin(), o.gaussians.end());
  for (std::size_t p = 0; p < out.size(); ++p) {
    for (std::size_t r = 0; r < refs[p].size(); ++r) {
      if (out[p].local[r] < 0) continue;
      grid.assignment[refs[p][r] >> 32][refs[p][r] & 0xffffffffu] = static_cast<std::int32_t>(offset[p] + out[p].local[r]);
      ++grid.assigned_points;
    }
  }
  return grid;
}

}  // namespace

BucketGrid buildBucketGrid(const std::vector<std::vector<Eigen::Vector3d>>& world, const RefineOptions& options) {
  return buildBucketGridOf(
      world.size(), [&](std::size_t s, std::size_t k) { return world[s][k]; },
      [&](std::size_t s) { return world[s].size(); }, options);
}

BucketGrid buildBucketGrid(const std::vector<std::vector<Eigen::Vector3d>>& scans,
                           const std::vector<geometry::Pose3>& poses, const RefineOptions& options) {
  if (poses.size() != scans.size()) throw std::invalid_argument("buildBucketGrid: one pose per scan");
  return buildBucketGridOf(
      scans.size(), [&](std::size_t s, std::size_t k) { return Eigen::Vector3d(poses[s] * scans[s][k]); },
      [&](std::size_t s) { return scans[s].size(); }, options);
}

}  // namespace mapstation::refine
