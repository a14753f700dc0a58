// pipeline::exportPart, the one export call of `mapstation export` and the GUI's Export panel:
// why a part is unavailable, the extension checks, the grid's image converted to PNG, a grid and
// plan held in memory exported as they are, and the robot path refused for times the time model
// does not give.
#include "mapstation/pipeline/session_export.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <iterator>

#include "mapstation/io/grid_map_io.hpp"
#include "mapstation/mapping/grid_diff.hpp"
#include "mapstation/pipeline/plan_export.hpp"
#include "test_data.hpp"
#include "tiny_session.hpp"

namespace mapstation::pipeline {
namespace {

namespace fs = std::filesystem;

std::string fileText(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

struct NoProgress : Progress {
  void report(double, const std::string&) override {}
};

geometry::OccupancyGrid room() {
  geometry::OccupancyGrid grid(20, 10, 0.1, geometry::Occupancy::Free);
  for (int x = 0; x < grid.width; ++x) grid.at(x, 0) = geometry::Occupancy::Occupied;
  grid.at(5, 5) = geometry::Occupancy::Unknown;
  return grid;
}

TEST(SessionExport, SaysWhyAPartIsUnavailable) {
  const fs::path folder = test::freshTempDir("session_export_why");
  session::Session s = test::writeTinySession(folder / "s", 3);
  EXPECT_EQ(exportUnavailable(s, ExportPart::Map), "");
  EXPECT_EQ(exportUnavailable(s, ExportPart::Poses, session::PoseSet::Initial), "");
  EXPECT_EQ(exportUnavailable(s, ExportPart::Poses, session::PoseSet::Refined), "no scan has refined poses yet");
  EXPECT_EQ(exportUnavailable(s, ExportPart::Grid), "the session has no grid map yet (run the flatten step)");
  EXPECT_EQ(exportUnavailable(s, ExportPart::Plan), "the session has no plan yet (run the plan step)");
  EXPECT_EQ(exportUnavailable(s, ExportPart::RobotPath), "the session has no plan yet (run the plan step)");
  s.scans[1].initial.reset();
  EXPECT_EQ(exportUnavailable(s, ExportPart::Map), "scan " + std::to_string(s.scans[1].id) + " has no pose yet (run the odometry step)");
  s.scans.clear();
  EXPECT_EQ(exportUnavailable(s, ExportPart::Map), "the session has no scans");
}

TEST(SessionExport, RefusesAnOutputWhoseExtensionThePartDoesNotTake) {
  const fs::path folder = test::freshTempDir("session_export_ext");
  const session::Session s = test::writeTinySession(folder / "s", 2);
  NoProgress progress;
  ExportRequest r;
  r.part = ExportPart::PlanReport;
  r.output = folder / "report.txt";
  try {
    exportPart(s, r, progress);
    FAIL() << "no error";
  } catch (const ExportError& e) {
    EXPECT_EQ(std::string(e.what()), (folder / "report.txt").string() + ": the plan report is written as .json");
  }
  EXPECT_FALSE(fs::exists(folder / "report.txt"));
  r.part = ExportPart::Map;
  r.output = folder / "map.xyz";
  EXPECT_THROW(exportPart(s, r, progress), std::exception);
  EXPECT_FALSE(fs::exists(folder / "map.xyz"));
}

TEST(SessionExport, TheGridImageAsPngHoldsTheSameCells) {
  const fs::path folder = test::freshTempDir("session_export_png");
  session::Session s = test::writeTinySession(folder / "s", 2);
  io::writeGridMap(folder / "s" / "map.yaml", room());
  s.grid_map = "map.yaml";
  NoProgress progress;
  ExportRequest r;
  r.part = ExportPart::Grid;
  r.output = folder / "out.yaml";
  r.grid_image = ".png";
  const ExportResult result = exportPart(s, r, progress);
  ASSERT_EQ(result.written.size(), 2u);
  EXPECT_EQ(result.written[0], folder / "out.yaml");
  EXPECT_EQ(result.written[1], folder / "out.png");
  EXPECT_EQ(fileText(folder / "out.png").substr(1, 3), "PNG");
  EXPECT_EQ(io::readGridMap(folder / "out.yaml").cells, room().cells);
  // The session's own format asked: the image is copied.
  r.grid_image = ".pgm";
  r.output = folder / "copy.yaml";
  exportPart(s, r, progress);
  EXPECT_EQ(fileText(folder / "copy.pgm"), fileText(folder / "s" / "map.pgm"));
  r.grid_image = ".bmp";
  EXPECT_THROW(exportPart(s, r, progress), ExportError);
}

TEST(SessionExport, AGridAndPlanInMemoryAreExportedAsTheyAre) {
  const fs::path folder = test::freshTempDir("session_export_memory");
  session::Session s = test::writeTinySession(folder / "s", 2);
  io::writeGridMap(folder / "s" / "map.yaml", room());
  s.grid_map = "map.yaml";
  // An edit not saved: one more occupied cell, and a plan made but not written.
  auto layers = std::make_shared<mapping::GridLayers>();
  layers->grid = room();
  layers->grid.at(3, 3) = geometry::Occupancy::Occupied;
  s.grid_data = layers;
  s.revisions.grid = 7;
  auto plan = std::make_shared<session::PlanData>();
  plan->csv = "x,y,t\n0.0000,0.0000,0.000\n1.0000,0.0000,2.000\n";
  s.plan_data = plan;
  s.plan = "plan.csv";
  s.revisions.plan = 3;
  NoProgress progress;
  ExportRequest r;
  r.part = ExportPart::Grid;
  r.output = folder / "grid.yaml";
  exportPart(s, r, progress);
  EXPECT_EQ(io::readGridMap(folder / "grid.yaml").cells, layers->grid.cells);
  r.part = ExportPart::Plan;
  r.output = folder / "plan.csv";
  exportPart(s, r, progress);
  EXPECT_EQ(fileText(folder / "plan.csv"), plan->csv);
  EXPECT_FALSE(fs::exists(folder / "s" / "plan.csv")) << "exporting wrote into the session";
  // A straight 1 m leg from rest to rest takes 2 sqrt(1 / 0.3) = 3.65 s under the default
  // limits and at least 2.58 s ending at the highest speed reachable, not 2 s: a warning.
  r.part = ExportPart::RobotPath;
  r.output = folder / "robot.csv";
  const ExportResult other = exportPart(s, r, progress);
  ASSERT_EQ(other.warnings.size(), 1u);
  EXPECT_NE(other.warnings[0].find("1 of 1 segments (the first to vertex 1) take a time the time model"), std::string::npos)
      << other.warnings[0];
  plan->csv = "x,y,t\n0.0000,0.0000,0.000\n1.0000,0.0000,3.651\n";
  EXPECT_TRUE(exportPart(s, r, progress).warnings.empty());
  EXPECT_EQ(fileText(folder / "robot.csv"), "x,y,yaw,speed,t\n0.0000,0.0000,0.000000,0.0000,0.000\n1.0000,0.0000,0.000000,0.0000,3.651\n");
}

}  // namespace
}  // namespace mapstation::pipeline
