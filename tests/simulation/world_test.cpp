// World and scenario files: the shipped assets load and describe what they claim, repeats
// expand as documented, and every kind of bad input is an IoError naming file and location.
#include <gtest/gtest.h>

#include <cstdlib>
#include <variant>

#include "mapstation/io/error.hpp"
#include "mapstation/simulation/scenario.hpp"
#include "mapstation/simulation/world.hpp"
#include "test_data.hpp"

namespace ms = mapstation::simulation;
using mapstation::io::IoError;

namespace {

ms::World assetWorld(const std::string& scenario) {
  return ms::loadWorld(ms::loadScenario(ms::scenarioPath(ms::findAssetsDir(), scenario)).world_file);
}

template <class T>
std::size_t countShapes(const ms::World& world) {
  std::size_t n = 0;
  for (const auto& p : world.primitives) n += std::holds_alternative<T>(p.shape);
  return n;
}

// Runs `f`, expects an IoError, and returns its message.
template <class F>
std::string ioErrorOf(F&& f) {
  try {
    f();
  } catch (const IoError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no IoError thrown";
  return {};
}

}  // namespace

TEST(World, GarageHasWallsPillarsCarsRampAndClutter) {
  const ms::World world = assetWorld("garage");
  EXPECT_EQ(world.name, "garage");
  const auto bounds = world.bounds();
  // 40 x 30 m inside, walls and slabs 0.3-0.5 m thick outside that.
  EXPECT_NEAR(bounds.min().x(), -0.5, 1e-9);
  EXPECT_NEAR(bounds.max().x(), 40.5, 1e-9);
  EXPECT_NEAR(bounds.max().y(), 30.5, 1e-9);
  EXPECT_GT(world.primitives.size(), 150u);
  EXPECT_GE(countShapes<ms::Cylinder>(world), 8u);  // round pillars, wheels, pipes, bins
  EXPECT_GE(countShapes<ms::Quad>(world), 10u);     // ramp, markings, signs, doors
  std::size_t rotated = 0, pillars = 0, cars = 0, ramps = 0;
  for (const auto& p : world.primitives) {
    if (const auto* box = std::get_if<ms::Box>(&p.shape); box && !box->rotation.isIdentity()) ++rotated;
    pillars += p.label.find("pillar") != std::string::npos;
    cars += p.label == "car body";
    ramps += p.label == "ramp";
  }
  EXPECT_GE(rotated, 3u);
  EXPECT_GE(pillars, 12u);
  EXPECT_GE(cars, 20u);
  EXPECT_EQ(ramps, 1u);
  // The ceiling is at 2.6 m: a point just below it is clear, one inside the slab is not.
  EXPECT_GT(world.clearance({20, 20, 2.1}), 0.0);
  EXPECT_EQ(world.clearance({20, 20, 2.7}), 0.0);
}

TEST(World, WarehouseCoversMoreThan3000SquareMetresWithRacks) {
  const ms::World world = assetWorld("warehouse");
  const int floor = [&] {
    for (std::size_t i = 0; i < world.primitives.size(); ++i) {
      if (world.primitives[i].label == "floor") return static_cast<int>(i);
    }
    return -1;
  }();
  ASSERT_GE(floor, 0);
  const auto floor_box = ms::bounds(world.primitives[static_cast<std::size_t>(floor)].shape);
  // Interior 62 x 52 m = 3224 m^2 (the floor slab extends 0.5 m under the walls).
  const double interior = (floor_box.sizes().x() - 1.0) * (floor_box.sizes().y() - 1.0);
  EXPECT_GT(interior, 3000.0);
  std::size_t uprights = 0, beams = 0, loads = 0;
  for (const auto& p : world.primitives) {
    uprights += p.label == "rack upright";
    beams += p.label == "rack beam";
    loads += p.label.find("load") != std::string::npos;
  }
  EXPECT_EQ(uprights, 18u * 6 * 4);
  EXPECT_EQ(beams, 18u * 4 * 4);
  EXPECT_GT(loads, 1000u);
}

TEST(World, RepeatsExpandGridsOffsetsGroupsAndSkips) {
  const ms::World world = ms::loadWorld(mapstation::test::testDataFile("simulation/repeat_world.json"));
  // posts: 3 x 2 grid minus one skipped cell; the group (2 discs + 1 sign) twice; one box.
  ASSERT_EQ(world.primitives.size(), 5u + 6u + 1u);
  EXPECT_EQ(world.primitives[0].label, "post");
  const auto& last_post = std::get<ms::Box>(world.primitives[4].shape);
  EXPECT_TRUE(last_post.center.isApprox(Eigen::Vector3d(4.0, 5.0, 0.5)));  // cell (2, 1); (1, 1) skipped
  const auto& upper_disc = std::get<ms::Cylinder>(world.primitives[9].shape);
  EXPECT_TRUE(upper_disc.base.isApprox(Eigen::Vector3d(4.0, 1.0, 10.0)));
  EXPECT_EQ(world.surfaces[static_cast<std::size_t>(world.primitives[9].surface)].name, "b");
  const auto& turned = std::get<ms::Box>(world.primitives[11].shape);
  const auto bounds = ms::bounds(turned);
  EXPECT_NEAR(bounds.sizes().x(), 1.0, 1e-12);  // yawed by 90 deg: 2 x 1 becomes 1 x 2
  EXPECT_NEAR(bounds.sizes().y(), 2.0, 1e-12);
}

TEST(World, BadFilesNameFileAndLocation) {
  const auto syntax = mapstation::test::testDataFile("simulation/bad_syntax_world.json");
  std::string message = ioErrorOf([&] { ms::loadWorld(syntax); });
  EXPECT_NE(message.find("bad_syntax_world.json"), std::string::npos) << message;
  EXPECT_NE(message.find("byte"), std::string::npos) << message;

  const auto typo = mapstation::test::testDataFile("simulation/bad_typo_world.json");
  message = ioErrorOf([&] { ms::loadWorld(typo); });
  EXPECT_NE(message.find("primitives[1].lenght: unknown key"), std::string::npos) << message;

  message = ioErrorOf([&] { ms::loadWorld(mapstation::test::testDataFile("simulation/missing.json")); });
  EXPECT_NE(message.find("missing.json"), std::string::npos) << message;
}

TEST(World, InvalidPrimitivesAreRefused) {
  const auto check = [](const char* text, const char* expected) {
    const auto json = nlohmann::json::parse(text);
    const std::string message = ioErrorOf([&] { ms::worldFromJson(json, "inline.json"); });
    EXPECT_NE(message.find(expected), std::string::npos) << message;
    EXPECT_NE(message.find("inline.json"), std::string::npos) << message;
  };
  check(R"({"name":"w","surfaces":{"a":1},"primitives":[{"type":"box","min":[0,0,0],"max":[1,1,1],"surface":"b"}]})",
        "primitives[0].surface: unknown surface \"b\"");
  check(R"({"name":"w","surfaces":{"a":1},"primitives":[{"type":"sphere","surface":"a"}]})", "unknown type \"sphere\"");
  check(R"({"name":"w","surfaces":{"a":1},"primitives":[{"type":"box","center":[0,0],"size":[1,1,1],"surface":"a"}]})",
        "primitives[0].center: expected an array of 3 numbers");
  check(R"({"name":"w","surfaces":{"a":1},"primitives":[{"type":"box","center":[0,0,0],"size":[1,-1,1],"surface":"a"}]})",
        "every size must be positive");
  check(R"({"name":"w","surfaces":{"a":1},"primitives":[{"type":"cylinder","base":[0,0,0],"length":1,"radius":0,"surface":"a"}]})",
        "radius: must be positive");
  check(R"({"name":"w","surfaces":{"a":1},"primitives":[{"type":"quad","origin":[0,0,0],"edge_u":[1,0,0],"edge_v":[2,0,0],"surface":"a"}]})",
        "must span a parallelogram");
  check(R"({"name":"w","surfaces":{"a":300},"primitives":[]})", "reflectivity must be in [0, 255]");
  check(R"({"name":"w","surfaces":{"a":1},"primitives":[]})", "the world has no primitive");
  // Absurd repeat counts are refused before anything is allocated.
  check(R"({"name":"w","surfaces":{"a":1},"primitives":[{"type":"box","min":[0,0,0],"max":[1,1,1],"surface":"a",
           "grid":{"count":[10000,10000,10000],"step":[1,1,1]}}]})",
        "cells");
  check(R"({"name":"w","surfaces":{"a":1},"primitives":[{"type":"box","min":[0,0,0],"max":[1,1,1],"surface":"a",
           "grid":{"count":[2.5,1,1]}}]})",
        "whole number");
  check(R"({"name":"w","surfaces":{"a":1},"primitives":[{"type":"group","grid":{"count":[400,400,1]},"children":[
           {"type":"box","min":[0,0,0],"max":[1,1,1],"surface":"a"},{"type":"box","min":[0,0,0],"max":[1,1,1],"surface":"a"}]}]})",
        "more than 200000 primitives");
}

TEST(Scenario, ShippedScenariosLoadWithDocumentedFigures) {
  const auto assets = ms::findAssetsDir();
  const auto names = ms::scenarioNames(assets);
  ASSERT_GE(names.size(), 2u);
  EXPECT_NE(std::find(names.begin(), names.end(), "garage"), names.end());
  EXPECT_NE(std::find(names.begin(), names.end(), "warehouse"), names.end());
  const ms::Scenario garage = ms::loadScenario(ms::scenarioPath(assets, "garage"));
  EXPECT_EQ(garage.name, "garage");
  EXPECT_TRUE(std::filesystem::exists(garage.world_file));
  EXPECT_DOUBLE_EQ(garage.trajectory.speed, 1.0);
  EXPECT_DOUBLE_EQ(garage.trajectory.still_time, 2.0);
  EXPECT_DOUBLE_EQ(garage.range_noise_sigma, 0.02);
  EXPECT_GT(garage.imu_noise.gyro_noise_density, 0.0);
  EXPECT_GT(garage.imu_noise.accel_bias_random_walk, 0.0);
  EXPECT_TRUE(garage.imu_from_lidar.translation().isApprox(Eigen::Vector3d(0.04, -0.02, 0.09)));
  EXPECT_TRUE(garage.imu_from_lidar.linear().isIdentity());
}

TEST(Scenario, BadScenariosAndAssetFoldersAreRefused) {
  const auto dir = mapstation::test::testDataFile("simulation");
  std::string message = ioErrorOf([&] { ms::loadScenario(dir / "bad_radius_scenario.json"); });
  EXPECT_NE(message.find("corner_radius 3 is too large"), std::string::npos) << message;
  message = ioErrorOf([&] { ms::scenarioPath(ms::findAssetsDir(), "moon"); });
  EXPECT_NE(message.find("unknown scenario \"moon\" (known: garage, warehouse)"), std::string::npos) << message;
  message = ioErrorOf([&] { ms::findAssetsDir(dir); });  // no scenarios/ below it
  EXPECT_NE(message.find("--assets"), std::string::npos) << message;
}

TEST(Scenario, EnvironmentVariableChoosesTheAssetsFolder) {
  const auto fresh = mapstation::test::freshTempDir("sim_assets_env");
  std::filesystem::create_directories(fresh / "scenarios");
  const char* previous = std::getenv("MAPSTATION_ASSETS");
  const std::string saved = previous ? previous : "";
  ::setenv("MAPSTATION_ASSETS", fresh.c_str(), 1);
  const auto found = ms::findAssetsDir();
  const auto source_assets = ms::findAssetsDir(MAPSTATION_TEST_SOURCE_ASSETS);  // --assets beats the variable
  ::unsetenv("MAPSTATION_ASSETS");
  EXPECT_EQ(found, fresh);
  EXPECT_EQ(source_assets, std::filesystem::path(MAPSTATION_TEST_SOURCE_ASSETS));
  EXPECT_NE(ms::findAssetsDir(), fresh);  // back to the source tree's assets
  if (previous) ::setenv("MAPSTATION_ASSETS", saved.c_str(), 1);
}
