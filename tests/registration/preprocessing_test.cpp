// Range filter, voxel downsampling, k-NN normals and the robust kernels.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "mapstation/registration/kdtree.hpp"
#include "mapstation/registration/local_geometry.hpp"
#include "mapstation/registration/preprocessing.hpp"
#include "mapstation/registration/robust_kernel.hpp"

namespace reg = mapstation::registration;
using Eigen::Vector3d;

TEST(RegistrationPreprocessing, RangeFilterDropsNearFarAndNonFinite) {
  const std::vector<Vector3d> in = {{0.5, 0, 0}, {2, 0, 0}, {0, 50, 0}, {NAN, 1, 1}, {0, 0, -3}, {INFINITY, 0, 0}};
  const auto out = reg::filterRange(in, 1.0, 10.0, 2);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0], Vector3d(2, 0, 0));
  EXPECT_EQ(out[1], Vector3d(0, 0, -3));
  EXPECT_EQ(reg::filterRange(in, 0.0, 0.0).size(), 4u);  // no limits: only the non-finite go
}

TEST(RegistrationPreprocessing, VoxelDownsampleAveragesEachVoxelInFirstSeenOrder) {
  const std::vector<Vector3d> in = {{0.1, 0.1, 0.1}, {1.2, 0.1, 0.1}, {0.3, 0.3, 0.3}, {NAN, 0, 0},
                                    {1.4, 0.3, 0.5}, {-0.2, 0.1, 0.1}};
  const auto out = reg::voxelDownsample(in, 1.0, 1);
  ASSERT_EQ(out.size(), 3u);
  EXPECT_LT((out[0] - Vector3d(0.2, 0.2, 0.2)).norm(), 1e-12);
  EXPECT_LT((out[1] - Vector3d(1.3, 0.2, 0.3)).norm(), 1e-12);
  EXPECT_LT((out[2] - Vector3d(-0.2, 0.1, 0.1)).norm(), 1e-12);  // x < 0 is the voxel below
  EXPECT_EQ(reg::voxelDownsample(in, 0.0).size(), 5u);  // no voxel: the finite points as they are
}

TEST(RegistrationPreprocessing, VoxelDownsampleIsTheSameOnOneAndTwoThreads) {
  std::vector<Vector3d> in;
  for (int i = 0; i < 50000; ++i) in.emplace_back(std::sin(i * 0.37) * 20, std::cos(i * 0.11) * 15, (i % 97) * 0.03);
  EXPECT_EQ(reg::voxelDownsample(in, 0.2, 1), reg::voxelDownsample(in, 0.2, 2));
}

TEST(RegistrationPreprocessing, NormalsOfAPlaneAreItsNormal) {
  std::vector<Vector3d> plane;
  const Vector3d n = Vector3d(1, 2, 3).normalized();
  const Vector3d u = n.unitOrthogonal(), v = n.cross(u);
  for (int i = 0; i < 30; ++i) {
    for (int j = 0; j < 30; ++j) plane.push_back(0.1 * i * u + 0.1 * j * v + Vector3d(1, 1, 1));
  }
  const reg::KdTree tree(plane);
  const auto geometry = reg::estimateLocalGeometry(tree, 10, true, 2);
  ASSERT_EQ(geometry.normals.size(), plane.size());
  for (const auto& normal : geometry.normals) EXPECT_NEAR(std::abs(normal.dot(n)), 1.0, 1e-9);
  EXPECT_GT(geometry.covariances[400].trace(), 0.01);  // the in-plane spread of 10 neighbours
  EXPECT_LT(std::abs(n.dot(geometry.covariances[400] * n)), 1e-12);  // no spread across the plane
}

TEST(RegistrationPreprocessing, KdTreeFindsTheNearestWithinTheGate) {
  const reg::KdTree tree({{0, 0, 0}, {1, 0, 0}, {0, 2, 0}});
  std::uint32_t i = 9;
  double d2 = 0;
  ASSERT_TRUE(tree.nearest({0.9, 0.1, 0}, 1.0, i, d2));
  EXPECT_EQ(i, 1u);
  EXPECT_NEAR(d2, 0.02, 1e-12);
  EXPECT_FALSE(tree.nearest({5, 5, 5}, 1.0, i, d2));
  std::uint32_t idx[3];
  double dist[3];
  EXPECT_EQ(tree.knn({0, 1.6, 0}, 3, idx, dist), 3u);
  EXPECT_EQ(idx[0], 2u);
  EXPECT_FALSE(reg::KdTree().nearest({0, 0, 0}, 1e9, i, d2));
}

TEST(RegistrationPreprocessing, RobustKernelWeightsAreTheCostDerivatives) {
  for (auto type : {reg::RobustKernelType::None, reg::RobustKernelType::Huber, reg::RobustKernelType::Cauchy,
                    reg::RobustKernelType::Tukey}) {
    const reg::RobustKernel k{type, 0.3};
    for (double s : {0.01, 0.05, 0.2, 1.0}) {
      const double h = 1e-7;
      const double derivative = (k.cost(s + h) - k.cost(s - h)) / (2 * h);
      EXPECT_NEAR(k.weight(s), 2.0 * derivative, 1e-5) << reg::robustKernelName(type) << " s=" << s;
    }
    EXPECT_EQ(reg::robustKernelFromName(reg::robustKernelName(type)), type);
  }
  EXPECT_FALSE(reg::robustKernelFromName("welsch"));
}

// Registration minimises (1/2) sum rho: its costs are half of geometry's kernels. These are the
// formulas it had before the kernels were shared; the values must match to the bit.
TEST(RegistrationPreprocessing, RobustKernelKeepsItsHalfCostConvention) {
  for (double c : {0.05, 0.1, 0.3, 1.0}) {
    const double c2 = c * c;
    for (double s : {1e-6, 0.001, 0.0025, 0.01, 0.09, 0.5, 4.0}) {
      const reg::RobustKernel none{reg::RobustKernelType::None, c}, huber{reg::RobustKernelType::Huber, c},
          cauchy{reg::RobustKernelType::Cauchy, c}, tukey{reg::RobustKernelType::Tukey, c};
      EXPECT_EQ(none.cost(s), 0.5 * s);
      EXPECT_EQ(none.weight(s), 1.0);
      EXPECT_EQ(huber.cost(s), s <= c2 ? 0.5 * s : c * std::sqrt(s) - 0.5 * c2);
      EXPECT_EQ(huber.weight(s), s <= c2 ? 1.0 : c / std::sqrt(s));
      EXPECT_EQ(cauchy.cost(s), 0.5 * c2 * std::log1p(s / c2));
      EXPECT_EQ(cauchy.weight(s), 1.0 / (1.0 + s / c2));
      const double u = 1.0 - s / c2;
      EXPECT_EQ(tukey.cost(s), s >= c2 ? c2 / 6.0 : c2 / 6.0 * (1.0 - u * u * u));
      EXPECT_EQ(tukey.weight(s), s >= c2 ? 0.0 : u * u);
    }
  }
  // Geman-McClure is geometry's, but not one of registration's options.
  EXPECT_FALSE(reg::robustKernelFromName("geman_mcclure"));
}
