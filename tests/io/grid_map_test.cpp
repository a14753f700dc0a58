#include <gtest/gtest.h>

#include <fstream>

#include "mapstation/io/error.hpp"
#include "mapstation/io/grid_map_io.hpp"
#include "test_data.hpp"

using namespace mapstation;
using geometry::Occupancy;

namespace {

void writeText(const std::filesystem::path& p, const std::string& s) { std::ofstream(p) << s; }

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const io::IoError& e) {
    return e.what();
  }
  return "";
}

struct MapCase {
  const char* yaml;
  double free_area_m2;  // from shared/data/gridmaps/README.md (map_server's rule)
};

}  // namespace

TEST(GridMap, RealMapsMatchTheReadmeFreeAreas) {
  MAPSTATION_SHARED_DATA_OR_SKIP(root, "gridmaps");
  const MapCase cases[] = {
      {"ipa_lab_ipa/lab_ipa.yaml", 304.7},        // grayscale PNG
      {"ipa_freiburg52_scan/Freiburg52_scan.yaml", 356.0},  // gray + alpha
      {"ipa_office_a/office_a.yaml", 1529.5},     // RGBA
      {"fetch_office_2016/3_1_16_localization.yaml", 882.7},  // RGB
      {"fetch_office_2015/4_26_15.yaml", 973.0},  // 256 gray levels
      {"willow_2010/willow-2010-02-18-0.10.yaml", 1092.1},
      {"uos_rilo/rilo.yaml", 3638.8},
  };
  for (const auto& c : cases) {
    const std::filesystem::path yaml = root / c.yaml;
    SCOPED_TRACE(yaml.string());
    io::ReadReport report;
    const auto grid = io::readGridMap(yaml, &report);
    EXPECT_GT(grid.width, 0);
    EXPECT_NEAR(grid.freeArea(), c.free_area_m2, 0.001 * c.free_area_m2 + 0.1);
  }
}

TEST(GridMap, WarnsWhenUnknownGrayCountsAsFree) {
  MAPSTATION_SHARED_DATA_OR_SKIP(yaml, "gridmaps/uos_rilo/rilo.yaml");
  io::ReadReport report;
  const auto as_map_server = io::readGridMap(yaml, &report);
  ASSERT_EQ(report.warnings.size(), 1u);
  EXPECT_NE(report.warnings[0].find("205"), std::string::npos);
  io::GridLoadOptions options;
  options.gray205_as_unknown = true;
  const auto corrected = io::readGridMap(yaml, nullptr, options);
  // The image holds only 0, 205 and 254: once 205 is unknown, the 463,437 pixels of 254 stay
  // free (1158.6 m2). (The gridmaps README's "about 859 m2" does not match the pixel counts.)
  EXPECT_NEAR(corrected.freeArea(), 1158.59, 0.01);
  EXPECT_LT(corrected.freeArea(), 0.35 * as_map_server.freeArea());

  MAPSTATION_SHARED_DATA_OR_SKIP(willow, "gridmaps/willow_2010/willow-2010-02-18-0.10.yaml");
  io::ReadReport quiet;
  io::readGridMap(willow, &quiet);
  EXPECT_TRUE(quiet.warnings.empty());
}

TEST(GridMap, WriteReadRoundTrip) {
  const auto dir = test::freshTempDir("grid_roundtrip");
  geometry::OccupancyGrid grid(7, 5, 0.1);
  grid.origin_x = -1.25;
  grid.origin_y = 2.5;
  grid.origin_yaw = 0.1;
  for (int y = 0; y < grid.height; ++y)
    for (int x = 0; x < grid.width; ++x)
      grid.at(x, y) = (x + 2 * y) % 3 == 0 ? Occupancy::Occupied : (x + y) % 3 == 1 ? Occupancy::Free : Occupancy::Unknown;
  io::writeGridMap(dir / "map.yaml", grid);
  const auto back = io::readGridMap(dir / "map.yaml");
  EXPECT_EQ(back.width, 7);
  EXPECT_EQ(back.height, 5);
  EXPECT_DOUBLE_EQ(back.resolution, 0.1);
  EXPECT_DOUBLE_EQ(back.origin_x, -1.25);
  EXPECT_DOUBLE_EQ(back.origin_yaw, 0.1);
  EXPECT_EQ(back.cells, grid.cells);
  // Row 0 of the grid is the bottom row: it is the last row of the image.
  EXPECT_EQ(back.at(0, 0), Occupancy::Occupied);
}

TEST(GridMap, BadYamlIsRejectedWithFileAndLine) {
  const auto dir = test::freshTempDir("grid_bad");
  writeText(dir / "noimage.yaml", "resolution: 0.05\norigin: [0, 0, 0]\n");
  EXPECT_NE(errorOf([&] { io::readGridMapYaml(dir / "noimage.yaml"); }).find("missing required key 'image'"), std::string::npos);
  writeText(dir / "badres.yaml", "image: a.pgm\nresolution: fast\norigin: [0, 0, 0]\n");
  const std::string badres = errorOf([&] { io::readGridMapYaml(dir / "badres.yaml"); });
  EXPECT_NE(badres.find("badres.yaml: line 2"), std::string::npos) << badres;
  writeText(dir / "origin.yaml", "image: a.pgm\nresolution: 0.05\norigin: [0, 0]\n");
  EXPECT_NE(errorOf([&] { io::readGridMapYaml(dir / "origin.yaml"); }).find("origin: expected 3 numbers"), std::string::npos);
  writeText(dir / "thresh.yaml", "image: a.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nfree_thresh: 0.9\noccupied_thresh: 0.5\n");
  EXPECT_NE(errorOf([&] { io::readGridMapYaml(dir / "thresh.yaml"); }).find("free_thresh is larger"), std::string::npos);
  writeText(dir / "missingimage.yaml", "image: nothere.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n");
  const std::string missing = errorOf([&] { io::readGridMap(dir / "missingimage.yaml"); });
  EXPECT_NE(missing.find("nothere.pgm"), std::string::npos) << missing;
  EXPECT_NE(missing.find("does not exist"), std::string::npos) << missing;
  writeText(dir / "garbage.pgm", "P5\n10 10\n255\nxx");
  writeText(dir / "garbage.yaml", "image: garbage.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n");
  // A truncated PGM is caught by the header check before OpenCV allocates the image.
  const std::string truncated = errorOf([&] { io::readGridMap(dir / "garbage.yaml"); });
  EXPECT_NE(truncated.find("garbage.pgm: the header claims 10 × 10 pixels (100 bytes) but only 2 bytes follow it"),
            std::string::npos) << truncated;
  writeText(dir / "noise.png", "not an image at all");
  writeText(dir / "noise.yaml", "image: noise.png\nresolution: 0.05\norigin: [0, 0, 0]\n");
  EXPECT_NE(errorOf([&] { io::readGridMap(dir / "noise.yaml"); }).find("cannot decode"), std::string::npos);
  EXPECT_NE(errorOf([&] { io::readGridMapYaml(dir / "none.yaml"); }).find("does not exist"), std::string::npos);
}
