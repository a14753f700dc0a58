#include "mapstation/odometry/lidar_odometry_options.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <stdexcept>

#include "mapstation/odometry/lidar_odometry.hpp"

namespace mapstation::odometry {
namespace {

TEST(LidarOdometryOptions, DefaultsAndPresetsAreValid) {
  EXPECT_EQ(LidarOdometryOptions{}.validate(), "");
  EXPECT_EQ(LidarOdometryOptions::indoorWalking().validate(), "");
  EXPECT_EQ(LidarOdometryOptions::outdoorVehicle().validate(), "");
  // The presets differ where the environments differ.
  EXPECT_LT(LidarOdometryOptions::indoorWalking().max_range, LidarOdometryOptions::outdoorVehicle().max_range);
  EXPECT_LT(LidarOdometryOptions::indoorWalking().voxel_size, LidarOdometryOptions::outdoorVehicle().voxel_size);
}

struct BadCase {
  const char* field;
  std::function<void(LidarOdometryOptions&)> spoil;
};

TEST(LidarOdometryOptions, EachBadFieldIsNamed) {
  const double nan = std::nan("");
  const BadCase cases[] = {
      {"min_range", [](auto& o) { o.min_range = -1.0; }},
      {"max_range", [&](auto& o) { o.max_range = nan; }},
      {"max_range", [](auto& o) { o.max_range = 0.2; o.min_range = 0.5; }},
      {"voxel_size", [](auto& o) { o.voxel_size = -0.5; }},
      {"voxel_size", [&](auto& o) { o.voxel_size = nan; }},
      {"map_voxel_size", [](auto& o) { o.map_voxel_size = -0.1; }},
      {"max_points_per_voxel", [](auto& o) { o.max_points_per_voxel = 0; }},
      {"map_radius", [](auto& o) { o.map_radius = INFINITY; }},
      {"map_radius", [](auto& o) { o.map_radius = 0.1; }},
      {"initial_threshold", [](auto& o) { o.initial_threshold = 0.0; }},
      {"min_motion", [](auto& o) { o.min_motion = -0.1; }},
      {"min_threshold", [](auto& o) { o.min_threshold = 5.0; }},
      {"icp_max_iterations", [](auto& o) { o.icp_max_iterations = 0; }},
      {"icp_convergence", [](auto& o) { o.icp_convergence = 0.0; }},
      {"plane_neighbours", [](auto& o) { o.plane_neighbours = 2; }},
      {"planarity_ratio", [](auto& o) { o.planarity_ratio = 1.0; }},
      {"deskew_refinements", [](auto& o) { o.deskew_refinements = -1; }},
      {"point_to_point_reach", [](auto& o) { o.point_to_point_reach = -1.0; }},
      {"threads", [](auto& o) { o.threads = -2; }},
      {"degeneracy_ratio", [](auto& o) { o.degeneracy_ratio = 1.0; }},
      {"max_prediction_interval", [](auto& o) { o.max_prediction_interval = 0.0; }},
      {"reach_speed", [](auto& o) { o.reach_speed = -1.0; }},
      {"density_factor", [&](auto& o) { o.density_factor = nan; }},
  };
  for (const BadCase& c : cases) {
    LidarOdometryOptions o;
    c.spoil(o);
    const std::string error = o.validate();
    EXPECT_NE(error.find(c.field), std::string::npos) << "expected '" << c.field << "' in: " << error;
  }
}

TEST(LidarOdometryOptions, AutomaticMapVoxelCoversReachAndDensity) {
  const LidarOdometryOptions o;  // reach_speed 2 m/s, density_factor 3
  EXPECT_DOUBLE_EQ(o.autoMapVoxelSize(0.5, 0.5), 1.5);   // sparse keyframes: the spacing decides
  EXPECT_DOUBLE_EQ(o.autoMapVoxelSize(0.02, 0.5), 1.0);  // dense keyframes 0.5 s apart: the reach
  EXPECT_DOUBLE_EQ(o.autoMapVoxelSize(0.02, 0.1), 0.2);  // dense 10 Hz sweeps: the floor
  EXPECT_DOUBLE_EQ(o.autoMapVoxelSize(0.05, 0.0), 0.2);  // interval unknown: the spacing alone
  EXPECT_DOUBLE_EQ(o.autoMapVoxelSize(5.0, 10.0), 3.0);  // the ceiling
  // The default is automatic; explicit sizes are used as given.
  EXPECT_EQ(o.map_voxel_size, 0.0);
  EXPECT_EQ(o.voxel_size, 0.0);
  EXPECT_EQ(LidarOdometry(LidarOdometryOptions::indoorWalking()).mapVoxelSize(), 0.3);
}

TEST(LidarOdometryOptions, OdometryRefusesInvalidOptions) {
  LidarOdometryOptions o;
  o.voxel_size = -1.0;
  try {
    LidarOdometry odometry(o);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("voxel_size"), std::string::npos);
  }
  geometry::Pose3 bad = geometry::Pose3::Identity();
  bad.translation().x() = std::nan("");
  EXPECT_THROW(LidarOdometry(LidarOdometryOptions{}, bad), std::invalid_argument);
}

}  // namespace
}  // namespace mapstation::odometry
