#pragma once
// Nearest-neighbour search over a fixed set of 3D points (a k-d tree, nanoflann inside; its header
// stays out of ours). Read-only after construction, so queries may run from many threads.
#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <vector>

namespace mapstation::registration {

class KdTree {
 public:
  KdTree();
  // Copies the points and builds the tree.
  explicit KdTree(std::vector<Eigen::Vector3d> points);
  ~KdTree();
  KdTree(KdTree&&) noexcept;
  KdTree& operator=(KdTree&&) noexcept;

  const std::vector<Eigen::Vector3d>& points() const;
  std::size_t size() const { return points().size(); }
  bool empty() const { return points().empty(); }

  // The nearest point: false when the tree is empty or the nearest lies farther than
  // sqrt(max_squared_distance).
  bool nearest(const Eigen::Vector3d& query, double max_squared_distance, std::uint32_t& index,
               double& squared_distance) const;
  // Up to k nearest points, nearest first; returns how many were found (min(k, size())).
  std::size_t knn(const Eigen::Vector3d& query, std::size_t k, std::uint32_t* indices,
                  double* squared_distances) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mapstation::registration
