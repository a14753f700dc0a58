#include "mapstation/simulation/ray_caster.hpp"

#include <algorithm>
#include <array>
#include <limits>

namespace mapstation::simulation {
namespace {

constexpr int kSahBins = 16;
constexpr double kInf = std::numeric_limits<double>::infinity();
// Bounds the traversal stack (which never holds more than depth + 1 entries).
constexpr int kMaxDepth = 60;

double surfaceArea(const Eigen::AlignedBox3d& box) {
  if (box.isEmpty()) return 0.0;
  const Eigen::Vector3d e = box.sizes();
  return 2.0 * (e.x() * e.y() + e.y() * e.z() + e.z() * e.x());
}

// Entry distance of the ray into the box, or +inf when it misses within max_distance.
double boxEntry(const Eigen::AlignedBox3d& box, const Eigen::Vector3d& origin, const Eigen::Vector3d& inv_dir,
                double max_distance) {
  double t0 = 0.0, t1 = max_distance;
  for (int i = 0; i < 3; ++i) {
    double a = (box.min()[i] - origin[i]) * inv_dir[i];
    double b = (box.max()[i] - origin[i]) * inv_dir[i];
    if (a > b) std::swap(a, b);
    // NaN (0 * inf, a ray in the slab's plane) must not shrink the interval: compare so NaN is ignored.
    t0 = a > t0 ? a : t0;
    t1 = b < t1 ? b : t1;
    if (t0 > t1) return kInf;
  }
  return t0;
}

}  // namespace

RayCaster::RayCaster(const World& world, int max_leaf_size) : world_(world), max_leaf_size_(std::max(1, max_leaf_size)) {
  const std::size_t n = world.primitives.size();
  bounds_.reserve(n);
  centroids_.reserve(n);
  order_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    bounds_.push_back(simulation::bounds(world.primitives[i].shape));
    centroids_.push_back(bounds_.back().center());
    order_[i] = static_cast<std::uint32_t>(i);
  }
  if (n == 0) return;
  nodes_.reserve(2 * n);
  nodes_.push_back({});
  build(0, 0, static_cast<std::uint32_t>(n), 1);
}

void RayCaster::build(std::uint32_t node_index, std::uint32_t begin, std::uint32_t end, int depth) {
  depth_ = std::max(depth_, depth);
  Eigen::AlignedBox3d box, centroid_box;
  for (std::uint32_t i = begin; i < end; ++i) {
    box.extend(bounds_[order_[i]]);
    centroid_box.extend(centroids_[order_[i]]);
  }
  nodes_[node_index].box = box;
  const std::uint32_t count = end - begin;
  auto makeLeaf = [&] {
    nodes_[node_index].first = begin;
    nodes_[node_index].count = count;
  };
  if (count <= static_cast<std::uint32_t>(max_leaf_size_) || depth >= kMaxDepth) return makeLeaf();

  // Binned surface-area heuristic: for each axis, bin the centroids and evaluate the cost
  // area(left) * n_left + area(right) * n_right at every bin boundary.
  double best_cost = kInf;
  int best_axis = -1, best_split = 0;
  for (int axis = 0; axis < 3; ++axis) {
    const double lo = centroid_box.min()[axis], extent = centroid_box.max()[axis] - lo;
    if (extent <= 0.0) continue;
    std::array<Eigen::AlignedBox3d, kSahBins> bin_box;
    std::array<std::uint32_t, kSahBins> bin_count{};
    for (std::uint32_t i = begin; i < end; ++i) {
      const int b = std::min(kSahBins - 1, static_cast<int>(kSahBins * (centroids_[order_[i]][axis] - lo) / extent));
      bin_box[b].extend(bounds_[order_[i]]);
      ++bin_count[b];
    }
    std::array<double, kSahBins> right_area{};
    std::array<std::uint32_t, kSahBins> right_count{};
    Eigen::AlignedBox3d acc;
    std::uint32_t acc_count = 0;
    for (int b = kSahBins - 1; b > 0; --b) {
      acc.extend(bin_box[b]);
      acc_count += bin_count[b];
      right_area[b] = surfaceArea(acc);
      right_count[b] = acc_count;
    }
    acc.setEmpty();
    acc_count = 0;
    for (int split = 1; split < kSahBins; ++split) {
      acc.extend(bin_box[split - 1]);
      acc_count += bin_count[split - 1];
      if (acc_count == 0 || right_count[split] == 0) continue;
      const double cost = surfaceArea(acc) * acc_count + right_area[split] * right_count[split];
      if (cost < best_cost) {
        best_cost = cost;
        best_axis = axis;
        best_split = split;
      }
    }
  }
  // A split only pays when it beats testing every primitive of this node.
  if (best_axis < 0 || best_cost >= surfaceArea(box) * count) return makeLeaf();

  const double lo = centroid_box.min()[best_axis];
  const double extent = centroid_box.max()[best_axis] - lo;
  const auto middle = std::partition(order_.begin() + begin, order_.begin() + end, [&](std::uint32_t p) {
    const int b = std::min(kSahBins - 1, static_cast<int>(kSahBins * (centroids_[p][best_axis] - lo) / extent));
    return b < best_split;
  });
  const auto mid = static_cast<std::uint32_t>(middle - order_.begin());
  // Children are allocated as a consecutive pair, so an inner node stores only the left index.
  const auto left = static_cast<std::uint32_t>(nodes_.size());
  nodes_.push_back({});
  nodes_.push_back({});
  nodes_[node_index].first = left;
  nodes_[node_index].count = 0;
  build(left, begin, mid, depth + 1);
  build(left + 1, mid, end, depth + 1);
}

std::optional<WorldHit> RayCaster::cast(const Ray& ray, double max_distance) const {
  if (nodes_.empty()) return std::nullopt;
  const Eigen::Vector3d inv_dir = ray.direction.cwiseInverse();
  std::optional<WorldHit> best;
  double best_distance = max_distance;
  // Each stacked node keeps its entry distance, so it is skipped when a nearer hit came first.
  std::array<std::pair<std::uint32_t, double>, kMaxDepth + 2> stack;
  int top = 0;
  const double root_entry = boxEntry(nodes_[0].box, ray.origin, inv_dir, best_distance);
  if (root_entry == kInf) return std::nullopt;
  stack[top++] = {0, root_entry};
  while (top > 0) {
    const auto [node_index, entry] = stack[--top];
    if (entry > best_distance) continue;
    const Node& node = nodes_[node_index];
    if (node.count > 0) {
      for (std::uint32_t i = node.first; i < node.first + node.count; ++i) {
        const std::uint32_t p = order_[i];
        if (auto hit = intersect(world_.primitives[p].shape, ray, best_distance)) {
          best_distance = hit->distance;
          best = WorldHit{hit->distance, hit->normal, p};
        }
      }
      continue;
    }
    // Visit the nearer child first so the farther one is often culled by best_distance.
    const std::uint32_t a = node.first, b = node.first + 1;
    const double ta = boxEntry(nodes_[a].box, ray.origin, inv_dir, best_distance);
    const double tb = boxEntry(nodes_[b].box, ray.origin, inv_dir, best_distance);
    if (ta <= tb) {
      if (tb != kInf) stack[top++] = {b, tb};
      if (ta != kInf) stack[top++] = {a, ta};
    } else {
      if (ta != kInf) stack[top++] = {a, ta};
      if (tb != kInf) stack[top++] = {b, tb};
    }
  }
  return best;
}

std::optional<WorldHit> RayCaster::castBruteForce(const Ray& ray, double max_distance) const {
  std::optional<WorldHit> best;
  double best_distance = max_distance;
  for (std::size_t p = 0; p < world_.primitives.size(); ++p) {
    if (auto hit = intersect(world_.primitives[p].shape, ray, best_distance)) {
      best_distance = hit->distance;
      best = WorldHit{hit->distance, hit->normal, p};
    }
  }
  return best;
}

}  // namespace mapstation::simulation
