#include "mapstation/registration/kdtree.hpp"

#include <nanoflann.hpp>

namespace mapstation::registration {
namespace {

// nanoflann's dataset interface over our point vector.
struct PointsAdaptor {
  const std::vector<Eigen::Vector3d>* points = nullptr;
  std::size_t kdtree_get_point_count() const { return points->size(); }
  double kdtree_get_pt(std::size_t i, std::size_t dim) const { return (*points)[i][static_cast<Eigen::Index>(dim)]; }
  template <class Box>
  bool kdtree_get_bbox(Box&) const {
    return false;
  }
};

using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, PointsAdaptor, double, std::uint32_t>,
                                                 PointsAdaptor, 3, std::uint32_t>;

}  // namespace

struct KdTree::Impl {
  std::vector<Eigen::Vector3d> points;
  PointsAdaptor adaptor;
  std::unique_ptr<Tree> tree;
};

KdTree::KdTree() : impl_(std::make_unique<Impl>()) { impl_->adaptor.points = &impl_->points; }

KdTree::KdTree(std::vector<Eigen::Vector3d> points) : KdTree() {
  impl_->points = std::move(points);
  if (!impl_->points.empty()) {
    // Leaves of ~10 points: a good balance of tree depth and leaf scanning for 3D queries.
    impl_->tree = std::make_unique<Tree>(3, impl_->adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(10));
  }
}

KdTree::~KdTree() = default;
KdTree::KdTree(KdTree&&) noexcept = default;
KdTree& KdTree::operator=(KdTree&&) noexcept = default;

const std::vector<Eigen::Vector3d>& KdTree::points() const { return impl_->points; }

bool KdTree::nearest(const Eigen::Vector3d& query, double max_squared_distance, std::uint32_t& index,
                     double& squared_distance) const {
  if (!impl_->tree) return false;
  nanoflann::KNNResultSet<double, std::uint32_t, std::size_t> result(1);
  std::uint32_t i = 0;
  double d2 = 0.0;
  result.init(&i, &d2);
  // The worst distance starts at the gate, so the search prunes everything beyond it.
  d2 = max_squared_distance;
  impl_->tree->findNeighbors(result, query.data(), nanoflann::SearchParams());
  if (result.size() == 0) return false;
  index = i;
  squared_distance = d2;
  return true;
}

std::size_t KdTree::knn(const Eigen::Vector3d& query, std::size_t k, std::uint32_t* indices,
                        double* squared_distances) const {
  if (!impl_->tree || k == 0) return 0;
  nanoflann::KNNResultSet<double, std::uint32_t, std::size_t> result(k);
  result.init(indices, squared_distances);
  impl_->tree->findNeighbors(result, query.data(), nanoflann::SearchParams());
  return result.size();
}

}  // namespace mapstation::registration
