// `mapstation plan` as a user runs it: outputs, exit codes and the error messages for bad input.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "mapstation/io/grid_map_io.hpp"
#include "planning_test_maps.hpp"
#include "run_mapstation.hpp"
#include "test_data.hpp"

namespace mapstation {
namespace {

using geometry::Occupancy;

std::filesystem::path writeRoom(const std::filesystem::path& dir) {
  auto g = planning::test::blankGrid(100, 80);
  planning::test::fillRect(g, 5, 5, 95, 75, Occupancy::Free);
  planning::test::fillRect(g, 40, 30, 60, 50, Occupancy::Occupied);
  io::writeGridMap(dir / "room.yaml", g);
  return dir / "room.yaml";
}

TEST(PlanCli, WritesPathReportAndPicture) {
  const auto dir = test::freshTempDir("plan_cli_ok");
  const auto yaml = writeRoom(dir);
  const auto run = test::runMapstation({"plan", yaml.string(), "--radius", "0.25", "--vmax", "1", "--amax", "0.3",
                                        "--overlap", "0", "--start", "0.5,0.5", "--seed", "4", "-o",
                                        (dir / "p.csv").string(), "--json", (dir / "p.json").string(), "--png",
                                        (dir / "p.png").string(), "--generations", "40", "--time-limit", "30",
                                        "--robot-path", (dir / "p.yaml").string()});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("0 collisions"), std::string::npos) << run.out;
  EXPECT_EQ(test::readFileText(dir / "p.csv").rfind("x,y,t\n0.5000,0.5000,0.000\n", 0), 0u);
  const auto report = nlohmann::json::parse(test::readFileText(dir / "p.json"));
  EXPECT_EQ(report["collisions"], 0);
  EXPECT_GE(report["covered_fraction"].get<double>(), 0.99);
  EXPECT_TRUE(std::filesystem::exists(dir / "p.png"));
  EXPECT_EQ(report["options"]["tour_generations"], 40);
  EXPECT_TRUE(report["termination"] == "generation budget" || report["termination"] == "stalled") << report["termination"];
  const std::string robot = test::readFileText(dir / "p.yaml");
  EXPECT_EQ(robot.rfind("header:\n  frame_id: map\nposes:\n  - header:", 0), 0u) << robot.substr(0, 200);
  EXPECT_NE(robot.find("position: {x: 0.5000, y: 0.5000, z: 0.0}"), std::string::npos);
  // The older --budget is the same wall-clock cap as --time-limit; a robot path must be YAML or CSV.
  auto again = test::runMapstation({"plan", yaml.string(), "-o", (dir / "q.csv").string(), "--budget", "30",
                                    "--robot-path", (dir / "q.csv.robot.csv").string()});
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_EQ(test::readFileText(dir / "q.csv.robot.csv").rfind("x,y,yaw,speed,t\n", 0), 0u);
  again = test::runMapstation({"plan", yaml.string(), "-o", (dir / "q.csv").string(), "--robot-path",
                               (dir / "q.txt").string()});
  EXPECT_EQ(again.exit_code, 2);
  EXPECT_NE(again.err.find("--robot-path must end in .yaml"), std::string::npos) << again.err;
}

TEST(PlanCli, BadInputsNameTheCause) {
  const auto dir = test::freshTempDir("plan_cli_bad");
  const auto yaml = writeRoom(dir);
  const std::string out = (dir / "p.csv").string();
  // Start inside the pillar.
  auto run = test::runMapstation({"plan", yaml.string(), "--start", "2.5,2.0", "-o", out});
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.err.find("inside an obstacle"), std::string::npos) << run.err;
  // No free space.
  io::writeGridMap(dir / "solid.yaml", planning::test::blankGrid(20, 20));
  run = test::runMapstation({"plan", (dir / "solid.yaml").string(), "-o", out});
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.err.find("no free space"), std::string::npos) << run.err;
  // A YAML without resolution, and one whose image does not exist.
  std::ofstream(dir / "nores.yaml") << "image: room.pgm\norigin: [0, 0, 0]\n";
  run = test::runMapstation({"plan", (dir / "nores.yaml").string(), "-o", out});
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.err.find("resolution"), std::string::npos) << run.err;
  std::ofstream(dir / "noimage.yaml") << "image: missing.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n";
  run = test::runMapstation({"plan", (dir / "noimage.yaml").string(), "-o", out});
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.err.find("missing.pgm"), std::string::npos) << run.err;
  // Usage errors.
  EXPECT_EQ(test::runMapstation({"plan", yaml.string()}).exit_code, 2);  // no -o
  EXPECT_EQ(test::runMapstation({"plan", yaml.string(), "-o", out, "--radius", "x"}).exit_code, 2);
  EXPECT_EQ(test::runMapstation({"plan", yaml.string(), "-o", out, "--start", "1"}).exit_code, 2);
  EXPECT_EQ(test::runMapstation({"plan", yaml.string(), "-o", out, "--overlap", "3"}).exit_code, 2);
}

}  // namespace
}  // namespace mapstation
