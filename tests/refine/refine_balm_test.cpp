// Real data: the 30 BALM keyframes refined from their LIO poses (subsampled, few iterations to
// stay quick). Without ground truth the map must get sharper: lower mean map entropy and thinner
// planes than the input. The 30 % thickness goal is not asserted: it is not reached
// (see refine_bench and the README).
#include <gtest/gtest.h>

#include "../odometry/balm_keyframes.hpp"
#include "mapstation/geometry/voxel_downsample.hpp"
#include "mapstation/refine/map_quality.hpp"
#include "mapstation/refine/multiview_ndt.hpp"
#include "test_data.hpp"

namespace mr = mapstation::refine;

TEST(RefineBalm, MapGetsSharperThanTheLioPoses) {
  MAPSTATION_SHARED_DATA_OR_SKIP(folder, "lidar/balm_realworld_30_59");
  const auto data = mapstation::test::loadBalmKeyframes(folder);
  ASSERT_EQ(data.scans.size(), 30u);
  mr::RefineProblem problem;
  for (std::size_t i = 0; i < data.scans.size(); ++i) {
    mapstation::geometry::PointCloud xyz;
    xyz.points = data.scans[i].points;
    problem.scans.push_back(mapstation::geometry::voxelDownsample(xyz, 0.15).points);
    problem.poses.push_back(data.reference[i].pose);
  }
  mr::RefineOptions o;
  o.max_iterations = 8;
  const mr::RefineResult r = mr::refinePoses(problem, o);
  EXPECT_LT(r.final_cost, r.initial_cost);
  mr::MapQualityOptions q;
  q.max_entropy_queries = 20000;
  const mr::MapQuality before = mr::measureMapQuality(problem.scans, problem.poses, q);
  const mr::MapQuality after = mr::measureMapQuality(problem.scans, r.poses, q);
  EXPECT_LT(after.mean_map_entropy, before.mean_map_entropy) << before.summary() << "\n" << after.summary();
  EXPECT_LT(after.mean_plane_thickness, before.mean_plane_thickness) << before.summary() << "\n" << after.summary();
  // LIO poses are good: the refinement moves them by centimetres, not more.
  EXPECT_LT(mr::poseChange(problem.poses, r.poses).max_translation, 0.10);
}
