// Crop edits through the command line: `mapstation export --map` leaves the deleted points out,
// and a session.json with a malformed crop record fails with exit code 1 naming the file and the
// record, writing nothing.
#include <gtest/gtest.h>

#include <fstream>

#include "mapstation/io/point_cloud_io.hpp"
#include "mapstation/session/session.hpp"
#include "run_mapstation.hpp"
#include "test_data.hpp"

namespace ms = mapstation;

namespace {

// One scan: a 2 x 2 m floor (441 points) and a 5 x 5 block of points 1 m above its middle.
ms::session::Session writeSession(const std::filesystem::path& dir) {
  ms::geometry::PointCloud cloud;
  for (int i = 0; i <= 20; ++i)
    for (int j = 0; j <= 20; ++j) cloud.points.emplace_back(0.1 * i, 0.1 * j, 0.0);
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j) cloud.points.emplace_back(0.9 + 0.05 * i, 0.9 + 0.05 * j, 1.0);
  ms::io::writePointCloud(dir / "a.pcd", cloud);
  ms::session::Session s;
  ms::session::Scan scan;
  scan.id = 0;
  scan.file = "a.pcd";
  scan.initial = ms::geometry::Pose3::Identity();
  s.scans.push_back(scan);
  // The block from above: u = x, v = y, depth = z.
  ms::session::PointDeletion d;
  d.scan = 0;
  d.outline = {{0.85, 0.85}, {1.15, 0.85}, {1.15, 1.15}, {0.85, 1.15}};
  d.depth_min = 0.5;
  d.depth_max = 1.5;
  s.point_deletions.push_back(d);
  ms::session::saveSession(s, dir);
  return s;
}

}  // namespace

TEST(PointDeletionCli, ExportLeavesTheDeletedPointsOut) {
  const auto dir = ms::test::freshTempDir("crop_cli_export");
  writeSession(dir);
  const auto out = dir / "map.pcd";
  const auto run = ms::test::runMapstation({"export", dir.string(), "--map", out.string()});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("25 points deleted"), std::string::npos) << run.out;
  const auto map = ms::io::readPointCloud(out);
  EXPECT_EQ(map.size(), 441u);
  for (const auto& p : map.points) EXPECT_EQ(p.z(), 0.0);
}

TEST(PointDeletionCli, AMalformedRecordExitsWithOneNamingIt) {
  const auto dir = ms::test::freshTempDir("crop_cli_malformed");
  writeSession(dir);
  std::string text = ms::test::readFileText(dir / "session.json");
  const auto at = text.find("\"depth\"");
  ASSERT_NE(at, std::string::npos);
  text.insert(at, "\"size\": 3, ");
  std::ofstream(dir / "session.json") << text;
  const auto out = dir / "map.pcd";
  const auto run = ms::test::runMapstation({"export", dir.string(), "--map", out.string()});
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.err.find((dir / "session.json").string()), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("point_deletions[0]"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("size"), std::string::npos) << run.err;
  EXPECT_FALSE(std::filesystem::exists(out));
}
