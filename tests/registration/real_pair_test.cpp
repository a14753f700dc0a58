// The small_gicp pair (two real outdoor scans) from identity at 0.25 m voxels: every method within
// 2 cm / 0.3 deg of the reference (itself uncertain by about 2 cm / 0.23 deg).
#include <gtest/gtest.h>

#include "mapstation/io/point_cloud_io.hpp"
#include "mapstation/registration/register_clouds.hpp"
#include "mapstation/registration/transform_file.hpp"
#include "test_data.hpp"

namespace reg = mapstation::registration;
using mapstation::geometry::Pose3;

TEST(RegistrationRealData, SmallGicpPairFromIdentity) {
  MAPSTATION_SHARED_DATA_OR_SKIP(dir, "lidar/small_gicp_pair");
  const auto source = mapstation::io::readPointCloud(dir / "source.ply").points;
  const auto target = mapstation::io::readPointCloud(dir / "target.ply").points;
  const Pose3 reference = reg::readTransformFile(dir / "T_target_source.txt");
  for (auto m : {reg::RegistrationMethod::Icp, reg::RegistrationMethod::PlaneIcp, reg::RegistrationMethod::Ndt}) {
    reg::RegistrationOptions o;
    o.method = m;
    o.threads = 2;
    const auto r = reg::registerClouds(source, target, Pose3::Identity(), o);
    ASSERT_TRUE(r.converged()) << r.summary();
    const Pose3 d = reference.inverse() * r.T_target_source;
    EXPECT_LT(d.translation().norm(), 0.02) << r.summary();
    EXPECT_LT(Eigen::AngleAxisd(d.linear()).angle() * 180.0 / M_PI, 0.3) << r.summary();
    EXPECT_GT(r.fitness, 0.8) << r.summary();
  }
}
