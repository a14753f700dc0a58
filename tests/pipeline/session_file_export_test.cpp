// Exporting the grid map (YAML + image) and the plan (CSV) a session refers to.
#include "mapstation/pipeline/session_file_export.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <iterator>

#include "mapstation/io/error.hpp"
#include "test_data.hpp"

namespace mapstation::pipeline {
namespace {

namespace fs = std::filesystem;

std::string fileText(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void writeText(const fs::path& file, const std::string& text) {
  fs::create_directories(file.parent_path());
  std::ofstream(file, std::ios::binary) << text;
}

// A 3x2 PGM (free, occupied, unknown, ...) and its YAML under <folder>/maps.
session::Session sessionWithGrid(const fs::path& folder) {
  std::string pgm = "P5\n3 2\n255\n";
  for (const unsigned char v : {254, 0, 205, 254, 254, 0}) pgm.push_back(static_cast<char>(v));
  writeText(folder / "maps" / "floor.pgm", pgm);
  writeText(folder / "maps" / "floor.yaml",
            "image: floor.pgm\nresolution: 0.05\norigin: [1.0, -2.0, 0.0]\nnegate: 0\n"
            "occupied_thresh: 0.65\nfree_thresh: 0.196\n# flattened by MapStation\n");
  session::Session s;
  s.folder = folder;
  s.grid_map = "maps/floor.yaml";
  return s;
}

TEST(GridExportTest, CopiesTheYamlAndItsImageSideBySide) {
  const fs::path folder = test::freshTempDir("grid_export");
  const session::Session s = sessionWithGrid(folder / "session");
  const fs::path out = folder / "out" / "site_map.yaml";
  fs::create_directories(out.parent_path());

  const FileExportReport report = exportGridMap(s, out);
  ASSERT_EQ(report.written.size(), 2u);
  EXPECT_EQ(report.written[1], folder / "out" / "site_map.pgm");
  EXPECT_EQ(fileText(folder / "out" / "site_map.pgm"), fileText(folder / "session" / "maps" / "floor.pgm"));
  EXPECT_EQ(fileText(out),
            "image: site_map.pgm\nresolution: 0.05\norigin: [1.0, -2.0, 0.0]\nnegate: 0\n"
            "occupied_thresh: 0.65\nfree_thresh: 0.196\n# flattened by MapStation\n");

}

TEST(GridExportTest, QuotedImageNamesAndCommentsAreUnderstood) {
  const fs::path folder = test::freshTempDir("grid_export_quoted");
  session::Session s = sessionWithGrid(folder / "session");
  writeText(folder / "session" / "maps" / "floor.yaml", "resolution: 0.05\nimage: \"floor.pgm\"\norigin: [0, 0, 0]\n");
  exportGridMap(s, folder / "a.yaml");
  EXPECT_EQ(fileText(folder / "a.yaml"), "resolution: 0.05\nimage: a.pgm\norigin: [0, 0, 0]\n");
  EXPECT_TRUE(fs::exists(folder / "a.pgm"));

  writeText(folder / "session" / "maps" / "floor.yaml", "image: floor.pgm # the map\nresolution: 0.05\n");
  exportGridMap(s, folder / "b.yaml");
  EXPECT_EQ(fileText(folder / "b.pgm"), fileText(folder / "session" / "maps" / "floor.pgm"));
}

TEST(GridExportTest, NoGridMapYetIsAClearError) {
  session::Session s;
  try {
    exportGridMap(s, test::freshTempDir("grid_export_none") / "x.yaml");
    ADD_FAILURE();
  } catch (const ExportError& e) {
    EXPECT_EQ(std::string(e.what()), "the session has no grid map yet (run the flatten step)");
  }
}

TEST(GridExportTest, AMissingImageOrEntryFailsNamingTheFile) {
  const fs::path folder = test::freshTempDir("grid_export_broken");
  session::Session s = sessionWithGrid(folder / "session");
  fs::remove(folder / "session" / "maps" / "floor.pgm");
  try {
    exportGridMap(s, folder / "x.yaml");
    ADD_FAILURE();
  } catch (const io::IoError& e) {
    EXPECT_NE(std::string(e.what()).find("floor.pgm"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(folder / "x.yaml"));
  EXPECT_THROW(exportGridMap(s, folder / "session" / "maps" / "floor.yaml"), io::IoError);  // onto itself

  writeText(folder / "session" / "maps" / "floor.yaml", "resolution: 0.05\norigin: [0, 0, 0]\n");
  try {
    exportGridMap(s, folder / "x.yaml");
    ADD_FAILURE();
  } catch (const io::IoError& e) {
    EXPECT_NE(std::string(e.what()).find("no top-level 'image:' entry"), std::string::npos) << e.what();
  }
}

TEST(PlanExportTest, CopiesThePlan) {
  const fs::path folder = test::freshTempDir("plan_export");
  session::Session s;
  s.folder = folder / "session";
  s.plan = "plan/coverage.csv";
  writeText(s.folder / s.plan, "x,y,yaw\n0,0,0\n1,0,0\n1,1,1.5707963\n");
  const FileExportReport report = exportPlan(s, folder / "route.csv");
  EXPECT_EQ(report.written, std::vector<fs::path>{folder / "route.csv"});
  EXPECT_EQ(fileText(folder / "route.csv"), fileText(s.folder / s.plan));
  EXPECT_NE(report.summary().find("route.csv"), std::string::npos);
}

TEST(PlanExportTest, NoPlanYetIsAClearError) {
  session::Session s;
  try {
    exportPlan(s, test::freshTempDir("plan_export_none") / "x.csv");
    ADD_FAILURE();
  } catch (const ExportError& e) {
    EXPECT_EQ(std::string(e.what()), "the session has no plan yet (run the plan step)");
  }
}

}  // namespace
}  // namespace mapstation::pipeline
