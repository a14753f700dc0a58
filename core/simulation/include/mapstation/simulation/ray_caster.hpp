#pragma once
// Nearest-hit ray casting against a World through a bounding volume hierarchy (binned SAH),
// so a frame of tens of thousands of rays costs microseconds per ray even in a world of
// thousands of primitives. Read-only after construction: safe to share between threads.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <optional>
#include <vector>

#include "mapstation/simulation/world.hpp"

namespace mapstation::simulation {

struct WorldHit {
  double distance = 0.0;
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // unit, facing the ray
  std::size_t primitive = 0;                          // index into World::primitives
};

class RayCaster {
 public:
  // Keeps a reference to `world`, which must outlive the caster.
  explicit RayCaster(const World& world, int max_leaf_size = 2);

  // The nearest hit within max_distance, through the hierarchy.
  std::optional<WorldHit> cast(const Ray& ray, double max_distance) const;
  // The same answer by testing every primitive: the reference for tests.
  std::optional<WorldHit> castBruteForce(const Ray& ray, double max_distance) const;

  const World& world() const { return world_; }
  std::size_t nodeCount() const { return nodes_.size(); }
  int depth() const { return depth_; }

 private:
  struct Node {
    Eigen::AlignedBox3d box;
    std::uint32_t first = 0;  // leaf: first index into order_; inner: index of the left child
    std::uint32_t count = 0;  // leaf: number of primitives; inner: 0 (right child = first + 1)
  };
  void build(std::uint32_t node_index, std::uint32_t begin, std::uint32_t end, int depth);

  const World& world_;
  int max_leaf_size_;
  std::vector<Eigen::AlignedBox3d> bounds_;
  std::vector<Eigen::Vector3d> centroids_;
  std::vector<std::uint32_t> order_;
  std::vector<Node> nodes_;
  int depth_ = 0;
};

}  // namespace mapstation::simulation
