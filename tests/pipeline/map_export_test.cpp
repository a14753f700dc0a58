// The merged map: scans read, moved by their best pose, optionally voxel-downsampled, written by
// extension and read back.
#include "mapstation/pipeline/map_export.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <tuple>

#include "mapstation/io/point_cloud_io.hpp"
#include "test_data.hpp"
#include "tiny_session.hpp"

namespace mapstation::pipeline {
namespace {

using session::Session;

// The tiny session, with scan 1 given a refined pose (which must win over its initial one).
struct MapExportTest : ::testing::Test {
  void SetUp() override {
    folder = test::freshTempDir("map_export_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    session = test::writeTinySession(folder / "session", 4);
    refined = geometry::makePose(Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()).toRotationMatrix(),
                                 Eigen::Vector3d(1.0, 2.0, 0.0));
    session.scans[1].refined = refined;
  }

  // What the map must hold: each scan's points moved by its best pose, in scan order.
  geometry::PointCloud expectedMap() const {
    geometry::PointCloud all;
    for (std::size_t k = 0; k < session.scans.size(); ++k) {
      geometry::PointCloud c = test::tinyScanCloud(k);
      for (auto& p : c.points) p = *session.scans[k].bestPose() * p;
      all.append(c);
    }
    return all;
  }

  std::filesystem::path folder;
  Session session;
  geometry::Pose3 refined;
};

TEST_F(MapExportTest, EveryPointMovedByItsBestPose) {
  Progress quiet;
  const auto out = folder / "map.pcd";
  const MapExportReport report = exportMap(session, out, {}, quiet);
  EXPECT_EQ(report.scans, 4u);
  EXPECT_EQ(report.points_read, 32u);
  EXPECT_EQ(report.points_written, 32u);

  const geometry::PointCloud read = io::readPointCloud(out);
  const geometry::PointCloud expected = expectedMap();
  ASSERT_EQ(read.size(), expected.size());
  for (std::size_t i = 0; i < read.size(); ++i) {
    EXPECT_LT((read.points[i] - expected.points[i]).norm(), 1e-5) << "point " << i;
  }
  ASSERT_TRUE(read.hasIntensity());
  EXPECT_FLOAT_EQ(read.intensity[8], 10.f);  // first point of scan 1
}

TEST_F(MapExportTest, VoxelDownsamplingKeepsOneCentroidPerVoxel) {
  // With 1 m voxels each 2 cm cluster falls in one voxel; the second cluster of scan 0 and the
  // first of scan 3 (both near x = 3.25) share theirs, so that centroid mixes two scans.
  MapExportOptions options;
  options.voxel_size = 1.0;
  Progress quiet;
  const auto out = folder / "map_voxel.pcd";
  const MapExportReport report = exportMap(session, out, options, quiet);

  const geometry::PointCloud expected = expectedMap();
  std::map<std::tuple<long, long, long>, std::pair<Eigen::Vector3d, int>> voxels;
  for (const auto& p : expected.points) {
    auto& v = voxels[{std::lround(std::floor(p.x())), std::lround(std::floor(p.y())), std::lround(std::floor(p.z()))}];
    if (v.second == 0) v.first.setZero();
    v.first += p;
    ++v.second;
  }
  const geometry::PointCloud read = io::readPointCloud(out);
  ASSERT_EQ(read.size(), voxels.size());
  EXPECT_EQ(read.size(), 7u);  // 8 clusters, two of them in one voxel
  EXPECT_EQ(report.points_written, voxels.size());
  EXPECT_EQ(report.points_read, 32u);
  for (const auto& p : read.points) {
    const auto it = voxels.find({std::lround(std::floor(p.x())), std::lround(std::floor(p.y())), std::lround(std::floor(p.z()))});
    ASSERT_NE(it, voxels.end());
    EXPECT_LT((p - it->second.first / it->second.second).norm(), 1e-5);
  }
}

TEST_F(MapExportTest, WritesByExtension) {
  Progress quiet;
  for (const char* name : {"map.ply", "map.las"}) {
    const auto out = folder / name;
    exportMap(session, out, {}, quiet);
    const geometry::PointCloud read = io::readPointCloud(out);
    ASSERT_EQ(read.size(), 32u) << name;
    const geometry::PointCloud expected = expectedMap();
    for (std::size_t i = 0; i < read.size(); ++i) {
      EXPECT_LT((read.points[i] - expected.points[i]).norm(), 2e-3) << name << " point " << i;  // LAS: 1 mm
    }
  }
  EXPECT_THROW(exportMap(session, folder / "map.xyz", {}, quiet), io::IoError);
  EXPECT_FALSE(std::filesystem::exists(folder / "map.xyz"));
}

TEST_F(MapExportTest, AScanWithoutAnyPoseIsNamed) {
  session.scans[2].initial.reset();
  Progress quiet;
  try {
    exportMap(session, folder / "map.pcd", {}, quiet);
    ADD_FAILURE() << "exported a scan without a pose";
  } catch (const ExportError& e) {
    EXPECT_EQ(std::string(e.what()), "scan 2 (scans/scan_2.pcd) has no pose in any pose set, so it cannot be placed in the map");
  }
  EXPECT_FALSE(std::filesystem::exists(folder / "map.pcd"));
}

TEST_F(MapExportTest, AMissingScanFileIsAnIoErrorNamingIt) {
  std::filesystem::remove(folder / "session" / "scans" / "scan_1.pcd");
  Progress quiet;
  try {
    exportMap(session, folder / "map.pcd", {}, quiet);
    ADD_FAILURE();
  } catch (const io::IoError& e) {
    EXPECT_NE(std::string(e.what()).find("scan_1.pcd"), std::string::npos) << e.what();
  }
}

TEST_F(MapExportTest, CancelStopsBeforeWriting) {
  struct CancelAfterFirstScan : Progress {
    void report(double, const std::string&) override { ++reports; }
    bool cancelled() const override { return reports >= 1; }
    int reports = 0;
  } progress;
  EXPECT_THROW(exportMap(session, folder / "map.pcd", {}, progress), Cancelled);
  EXPECT_FALSE(std::filesystem::exists(folder / "map.pcd"));
}

TEST(MapExportOptionsTest, Validate) {
  MapExportOptions options;
  EXPECT_EQ(options.validate(), "");
  options.voxel_size = -0.1;
  EXPECT_NE(options.validate(), "");
  options.voxel_size = std::nan("");
  EXPECT_NE(options.validate(), "");
}

}  // namespace
}  // namespace mapstation::pipeline
