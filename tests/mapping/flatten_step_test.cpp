// The "flatten" pipeline step on a tiny session written to disk: options, new grid files that
// never overwrite the session's, the patch and its undo, and bad input.
#include "steps/flatten_step.hpp"

#include <gtest/gtest.h>

#include "mapstation/io/grid_map_io.hpp"
#include "mapstation/mapping/grid_diff.hpp"
#include "mapstation/io/point_cloud_io.hpp"
#include "mapstation/pipeline/step_registry.hpp"
#include "mapstation/session/command.hpp"
#include "run_mapstation.hpp"
#include "test_data.hpp"

namespace ms = mapstation;
using ms::geometry::Occupancy;

namespace {

// Two scans of a 4 x 4 m room (floor + walls 1 m high + a 0.4 m crate), sensor at 1 m height.
ms::session::Session writeRoomSession(const std::string& name) {
  const auto dir = ms::test::freshTempDir(name);
  ms::session::Session s;
  s.name = name;
  for (int k = 0; k < 2; ++k) {
    const Eigen::Vector3d origin(1.5 + k, 2.0, 1.0);
    ms::geometry::PointCloud cloud;
    for (double x = 0.01; x < 4.0; x += 0.03)
      for (double y = 0.01; y < 4.0; y += 0.03) {
        const bool crate = x > 2.5 && x < 3.0 && y > 2.5 && y < 3.0;
        cloud.points.push_back(Eigen::Vector3d(x, y, crate ? 0.4 : 0.0) - origin);
      }
    for (double t = 0.0; t < 4.0; t += 0.03)
      for (double z = 0.0; z < 1.0; z += 0.03) {
        cloud.points.push_back(Eigen::Vector3d(t, 0.0, z) - origin);
        cloud.points.push_back(Eigen::Vector3d(t, 4.0, z) - origin);
        cloud.points.push_back(Eigen::Vector3d(0.0, t, z) - origin);
        cloud.points.push_back(Eigen::Vector3d(4.0, t, z) - origin);
      }
    const std::string file = "scan_" + std::to_string(k) + ".pcd";
    ms::io::writePointCloud(dir / file, cloud);
    ms::session::Scan scan;
    scan.id = k;
    scan.file = file;
    ms::geometry::Pose3 pose = ms::geometry::Pose3::Identity();
    pose.translation() = origin;
    scan.initial = pose;
    s.scans.push_back(scan);
  }
  ms::session::saveSession(s, dir);
  return s;
}

ms::pipeline::StepResult runFlatten(const ms::session::Session& s, const nlohmann::json& options = nlohmann::json::object()) {
  ms::pipeline::Progress progress;
  return ms::pipeline::makeFlattenStep(options)->run(s, progress);
}

}  // namespace

TEST(FlattenStep, ReturnsANewGridInItsCommandAndSavingWritesIt) {
  ms::session::Session s = writeRoomSession("flatten_step_room");
  ms::pipeline::StepResult first = runFlatten(s);
  ASSERT_TRUE(first.command);
  EXPECT_EQ(first.summary.figures["grid"], "grid/map_1.yaml");
  EXPECT_EQ(first.summary.figures["scans"], 2);
  EXPECT_NEAR(first.summary.figures["free_area_m2"].get<double>(), 16.0 - 0.25, 0.8);
  ms::session::CommandStack stack;
  EXPECT_FALSE(std::filesystem::exists(s.resolve("grid/map_1.yaml")));  // run() writes nothing
  stack.push(s, std::move(first.command));
  EXPECT_EQ(s.grid_map, "grid/map_1.yaml");
  ASSERT_TRUE(s.grid_data);
  EXPECT_FALSE(std::filesystem::exists(s.resolve("grid/map_1.yaml")));
  ms::session::saveSession(s);  // the grid goes with session.json
  const auto grid = ms::io::readGridMap(s.resolve(s.grid_map));
  EXPECT_EQ(grid.cells, s.grid_data->grid.cells);
  EXPECT_FALSE(std::filesystem::exists(s.resolve("grid/map_1.nogo.png")));  // a fresh map has no zones
  const auto cell = [&](double x, double y) {
    return grid.at(static_cast<int>((x - grid.origin_x) / grid.resolution), static_cast<int>((y - grid.origin_y) / grid.resolution));
  };
  EXPECT_EQ(cell(2.75, 2.75), Occupancy::Occupied);  // the crate
  EXPECT_EQ(cell(1.0, 1.0), Occupancy::Free);
  EXPECT_EQ(cell(0.01, 2.0), Occupancy::Occupied);  // a wall

  // Again: a second file, the first one (which the session references) untouched.
  const auto before = ms::test::readFileText(s.resolve("grid/map_1.pgm"));
  ms::pipeline::StepResult second = runFlatten(s, {{"resolution", 0.1}});
  EXPECT_EQ(second.summary.figures["grid"], "grid/map_2.yaml");
  stack.push(s, std::move(second.command));
  EXPECT_EQ(s.grid_map, "grid/map_2.yaml");
  ms::session::saveSession(s);
  EXPECT_EQ(ms::test::readFileText(s.resolve("grid/map_1.pgm")), before);
  // Unsaved, a third run still takes a new name: the session names map_2 already.
  stack.undo(s);
  stack.redo(s);
  stack.undo(s);
  EXPECT_EQ(s.grid_map, "grid/map_1.yaml");
  stack.undo(s);
  EXPECT_EQ(s.grid_map, "");
}

TEST(FlattenStep, AnUnsavedGridsNameIsNotTakenAgain) {
  ms::session::Session s = writeRoomSession("flatten_step_unsaved");
  ms::session::CommandStack stack;
  stack.push(s, std::move(runFlatten(s).command));
  EXPECT_EQ(s.grid_map, "grid/map_1.yaml");
  ms::pipeline::StepResult again = runFlatten(s);
  EXPECT_EQ(again.summary.figures["grid"], "grid/map_2.yaml");
}

TEST(FlattenStep, ExplicitOutputAndItsGuard) {
  ms::session::Session s = writeRoomSession("flatten_step_output");
  const auto out = ms::test::freshTempDir("flatten_step_output_target") / "room.yaml";
  ms::pipeline::StepResult r = runFlatten(s, {{"output", out.string()}, {"poses", "initial"}});
  EXPECT_FALSE(std::filesystem::exists(out));
  ms::session::CommandStack stack;
  stack.push(s, std::move(r.command));
  ms::session::saveSession(s);
  EXPECT_TRUE(std::filesystem::exists(out));
  // The session's current grid is never overwritten.
  try {
    runFlatten(s, {{"output", out.string()}});
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("current grid map"), std::string::npos) << e.what();
  }
}

TEST(FlattenStep, OptionsAreCheckedByName) {
  EXPECT_NO_THROW(ms::pipeline::makeFlattenStep(nlohmann::json::object()));
  EXPECT_NO_THROW(ms::pipeline::makeFlattenStep({{"resolution", 0.1}, {"trace_rays", false}, {"min_obstacle_points", 3}}));
  const auto message = [](const nlohmann::json& options) {
    try {
      ms::pipeline::makeFlattenStep(options);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message({{"resolutoin", 0.1}}).find("resolutoin"), std::string::npos);
  EXPECT_NE(message({{"resolution", "fine"}}).find("resolution must be a number"), std::string::npos);
  EXPECT_NE(message({{"min_obstacle_points", 1.5}}).find("must be an integer"), std::string::npos);
  EXPECT_NE(message({{"trace_rays", 1}}).find("true or false"), std::string::npos);
  EXPECT_NE(message({{"max_height", 0.05}}).find("max_height"), std::string::npos);
  EXPECT_NE(message({{"poses", "magic"}}).find("poses"), std::string::npos);
  EXPECT_NE(message(nlohmann::json::array()).find("JSON object"), std::string::npos);
  // Reported options hold every field.
  const auto options = ms::pipeline::makeFlattenStep(nlohmann::json::object())->options();
  EXPECT_EQ(options["resolution"], 0.05);
  EXPECT_EQ(options["poses"], "best");
}

TEST(FlattenStep, IsRegisteredAndRefusesSessionsWithoutPoses) {
  const auto registry = ms::pipeline::StepRegistry::standard();
  EXPECT_TRUE(registry.isImplemented("flatten"));
  ms::session::Session s = writeRoomSession("flatten_step_no_poses");
  for (auto& scan : s.scans) scan.initial.reset();
  try {
    runFlatten(s);
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no scan has a best pose"), std::string::npos) << e.what();
  }
  ms::session::Session empty;
  empty.folder = s.folder;
  EXPECT_THROW(runFlatten(empty), std::runtime_error);
}
