// `mapstation` top level and `mapstation info` on every kind of file, run as the built binary.
#include <gtest/gtest.h>

#include <algorithm>

#include "mapstation/geometry/se3.hpp"
#include "mapstation/io/grid_map_io.hpp"
#include "mapstation/io/imu_io.hpp"
#include "mapstation/io/point_cloud_io.hpp"
#include "mapstation/io/posegraph_io.hpp"
#include "mapstation/io/scan_poses_io.hpp"
#include "mapstation/io/trajectory_io.hpp"
#include "mapstation/session/session.hpp"
#include "run_mapstation.hpp"
#include "test_data.hpp"

namespace mapstation {
namespace {

namespace fs = std::filesystem;
using test::runMapstation;

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }
std::size_t lines(const std::string& s) { return static_cast<std::size_t>(std::count(s.begin(), s.end(), '\n')); }

geometry::Trajectory straightLine(int n) {
  geometry::Trajectory t;
  for (int i = 0; i < n; ++i) {
    geometry::StampedPose p;
    p.t = 100.0 + 0.1 * i;
    p.pose = geometry::poseFromTaitBryan(Eigen::Vector3d(i * 0.5, 0, 0), {0, 0, 0.01 * i});
    t.push_back(p);
  }
  return t;
}

TEST(Cli, VersionHelpAndBadUsage) {
  const auto version = runMapstation({"--version"});
  EXPECT_EQ(version.exit_code, 0);
  EXPECT_TRUE(contains(version.out, "mapstation 0.")) << version.out;
  const auto help = runMapstation({"--help"});
  EXPECT_EQ(help.exit_code, 0);
  for (const char* command : {"info", "new", "simulate", "--batch", "export", "eval"}) {
    EXPECT_TRUE(contains(help.out, std::string("  ") + command)) << command;
  }
  EXPECT_EQ(runMapstation({"--frobnicate"}).exit_code, 2);
  const auto unknown = runMapstation({"frobnicate"});
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_TRUE(contains(unknown.err, "unknown command 'frobnicate'")) << unknown.err;
  const auto bad_option = runMapstation({"info", "--frobnicate", "x.pcd"});
  EXPECT_EQ(bad_option.exit_code, 2);
  EXPECT_TRUE(contains(bad_option.err, "usage: mapstation info")) << bad_option.err;
  EXPECT_EQ(runMapstation({"info"}).exit_code, 2);
  const auto info_help = runMapstation({"info", "--help"});
  EXPECT_EQ(info_help.exit_code, 0);
  EXPECT_TRUE(contains(info_help.out, "usage: mapstation info"));
}

TEST(InfoCli, DescribesEveryFormat) {
  const auto dir = test::freshTempDir("info_formats");
  geometry::PointCloud cloud;
  for (int i = 0; i < 50; ++i) {
    cloud.points.emplace_back(i * 0.1, -i * 0.2, 1.0);
    cloud.intensity.push_back(static_cast<float>(i));
    cloud.time.push_back(i * 1e-3);
  }
  io::writePointCloud(dir / "c.pcd", cloud);
  io::writePointCloud(dir / "c.ply", cloud);
  io::writePointCloud(dir / "c.las", cloud);
  io::writePointCloud(dir / "c.bin", cloud);
  const auto trajectory = straightLine(20);
  io::writeTrajectory(dir / "t.tum", trajectory, io::TrajectoryFormat::Tum);
  io::writeTrajectory(dir / "k.txt", trajectory, io::TrajectoryFormat::Kitti);
  geometry::ImuStream imu;
  for (int i = 0; i < 200; ++i) {
    geometry::ImuSample s;
    s.t = 5.0 + i * 0.005;
    s.acc = Eigen::Vector3d(0, 0, 9.80665);
    imu.push_back(s);
  }
  io::writeImu(dir / "imu.csv", imu, io::ImuFormat::HdmappingCsv);
  io::writeImu(dir / "imu.txt", imu, io::ImuFormat::PlainWhitespace);
  std::vector<io::ScanPose> scan_poses;
  for (int i = 0; i < 3; ++i) scan_poses.push_back({"scan_" + std::to_string(i) + ".las", trajectory[i].pose});
  io::writeScanPoses(dir / "poses.reg", scan_poses);
  io::PoseGraphFile graph;
  graph.dimension = 3;
  for (int i = 0; i < 4; ++i) graph.vertices3.push_back({i, trajectory[i].pose});
  for (int i = 0; i + 1 < 4; ++i)
    graph.edges3.push_back({i, i + 1, geometry::relativePose(trajectory[i].pose, trajectory[i + 1].pose)});
  io::writePoseGraph(dir / "g.g2o", graph);
  geometry::OccupancyGrid grid(20, 10, 0.05, geometry::Occupancy::Free);
  grid.at(3, 4) = geometry::Occupancy::Occupied;
  io::writeGridMap(dir / "map.yaml", grid);
  session::Session s;
  s.name = "tiny";
  for (int i = 0; i < 3; ++i) {
    session::Scan scan;
    scan.id = i;
    scan.file = "c.pcd";
    scan.odometry = trajectory[i].pose;
    s.scans.push_back(scan);
  }
  session::LoopClosure loop;
  loop.id = 1;
  loop.from = 0;
  loop.to = 2;
  s.loop_closures.push_back(loop);
  session::saveSession(s, dir);

  struct Expect { const char* file; std::vector<std::string> parts; };
  const std::vector<Expect> cases = {
      {"c.pcd", {"PCD", "points: 50", "intensity"}},
      {"c.ply", {"PLY", "points: 50"}},
      {"c.las", {"LAS 1.2", "points: 50"}},
      {"c.bin", {"points: 50"}},
      {"t.tum", {"trajectory (tum)", "poses: 20", "path length: 9.500 m"}},
      {"k.txt", {"trajectory (kitti)", "poses: 20"}},
      {"imu.csv", {"IMU (HDMapping CSV)", "samples: 200", "rate: 200.0 Hz", "mean |acc|: 9.80"}},
      {"imu.txt", {"IMU (whitespace", "samples: 200"}},
      {"poses.reg", {"scan poses (reg)", "scans: 3", "scan_0.las"}},
      {"g.g2o", {"pose graph (g2o, 3D)", "poses: 4", "edges: 3"}},
      {"map.yaml", {"grid map", "20 x 10 cells", "free: 0.5 m^2", "occupied: 0.0 m^2"}},
      {"session.json", {"MapStation session", "scans: 3", "odometry poses: 3", "1 proposed, 0 accepted"}},
  };
  for (const auto& c : cases) {
    const auto run = runMapstation({"info", (dir / c.file).string()});
    EXPECT_EQ(run.exit_code, 0) << c.file << ": " << run.err;
    for (const auto& part : c.parts) EXPECT_TRUE(contains(run.out, part)) << c.file << " lacks '" << part << "':\n" << run.out;
  }
  // A session folder works as well as its session.json, and several files in one call.
  const auto both = runMapstation({"info", dir.string(), (dir / "c.pcd").string()});
  EXPECT_EQ(both.exit_code, 0) << both.err;
  EXPECT_TRUE(contains(both.out, "MapStation session") && contains(both.out, "points: 50"));
}

TEST(InfoCli, BadInputExits1WithOneLineNamingTheFile) {
  const std::vector<std::pair<fs::path, std::string>> cases = {
      {test::testDataFile("clouds/truncated_binary.pcd"), "truncated_binary.pcd"},
      {test::testDataFile("clouds/compressed.laz"), "holds uncompressed LAS point data"},
      {test::testDataFile("clouds/huge_count.las"), "huge_count.las"},
      {test::testDataFile("clouds/not_multiple_of_16.bin"), "not_multiple_of_16.bin"},
      {test::testDataFile("text/tum_nan.txt"), "line"},
      {test::testDataFile("text/mixed_2d_3d.g2o"), "mixed_2d_3d.g2o"},
      {test::testDataFile("session/truncated.json"), "truncated.json"},
      {test::testDataFile("does_not_exist.pcd"), "file does not exist"},
  };
  for (const auto& [file, part] : cases) {
    const auto run = runMapstation({"info", file.string()});
    EXPECT_EQ(run.exit_code, 1) << file;
    EXPECT_EQ(lines(run.err), 1u) << run.err;
    EXPECT_TRUE(contains(run.err, part)) << run.err;
  }
}

TEST(InfoCli, RealFilesFromSharedData) {
  MAPSTATION_SHARED_DATA_OR_SKIP(root, "");
  const std::vector<std::pair<std::string, std::vector<std::string>>> cases = {
      {"posegraph/MIT.g2o", {"poses: 808", "edges: 827"}},
      {"posegraph/manhattan.g2o", {"poses: 3500", "initial guess: none"}},
      {"posegraph/w100.graph", {"TORO", "ignored lines: 40"}},
      {"lidar/fast_gicp_pair/251371071.pcd", {"points: 69792"}},
      {"lidar/balm_realworld_30_59/alidarPose.csv", {"poses: 177"}},
      {"lidar/evo_kitti00/KITTI_00_ORB.txt", {"poses: 4541"}},
      {"lidar/gtsam_points/continuous/imu.txt", {"samples: 23739", "rate: 100.0 Hz"}},
      {"gridmaps/uos_rilo/rilo.yaml", {"warning", "205"}},
  };
  for (const auto& [file, parts] : cases) {
    const auto run = runMapstation({"info", (root / file).string()});
    EXPECT_EQ(run.exit_code, 0) << file << ": " << run.err;
    for (const auto& part : parts) EXPECT_TRUE(contains(run.out, part)) << file << " lacks '" << part << "':\n" << run.out;
  }
  const auto xyz = runMapstation({"info", "--bin-layout", "xyz", (root / "lidar/gtsam_points/newer_06/raw_00.bin").string()});
  EXPECT_EQ(xyz.exit_code, 0) << xyz.err;
  EXPECT_TRUE(contains(xyz.out, "points: 25109")) << xyz.out;
}

}  // namespace
}  // namespace mapstation
