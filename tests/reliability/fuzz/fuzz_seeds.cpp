// fuzz_seeds OUT_DIR: small valid files of every format, written with our own writers into
// OUT_DIR/<target>/, so each fuzzer starts from inputs that pass the header checks (scripts/fuzz
// adds the real files of ../shared/data and tests/data). Multi-file targets get their parts
// joined with kPartSeparator.
#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <stdexcept>

#include "fuzz_targets.hpp"
#include "ros_seeds.hpp"
#include "mapstation/io/error.hpp"
#include "mapstation/io/grid_map_io.hpp"
#include "mapstation/io/imu_io.hpp"
#include "mapstation/io/point_cloud_io.hpp"
#include "mapstation/io/posegraph_io.hpp"
#include "mapstation/io/scan_poses_io.hpp"
#include "mapstation/io/trajectory_io.hpp"
#include "mapstation/session/session.hpp"

namespace fs = std::filesystem;
using namespace mapstation;

namespace {

std::string slurp(const fs::path& file) { return io::readWholeFile(file); }

void put(const fs::path& out, const std::string& target, const std::string& name, const std::string& bytes) {
  fs::create_directories(out / target);
  std::ofstream file(out / target / name, std::ios::binary);
  file << bytes;
  if (!file) throw std::runtime_error("cannot write " + (out / target / name).string());
}

std::string joined(std::initializer_list<std::string> parts) {
  std::string s;
  for (const std::string& p : parts) {
    if (!s.empty()) s += mapstation::fuzz::kPartSeparator;
    s += p;
  }
  return s;
}

geometry::PointCloud smallCloud(std::size_t n) {
  geometry::PointCloud c;
  for (std::size_t i = 0; i < n; ++i) {
    const double a = 0.7 * static_cast<double>(i);
    c.points.emplace_back(std::cos(a) * 3.0, std::sin(a) * 2.0, 0.1 * static_cast<double>(i));
    c.intensity.push_back(static_cast<float>(i % 7));
    c.time.push_back(0.001 * static_cast<double>(i));
    c.rgb.push_back({static_cast<std::uint16_t>(i), 2, 3});
  }
  return c;
}

geometry::Pose3 poseAt(int i) {
  geometry::Pose3 p = geometry::Pose3::Identity();
  p.rotate(Eigen::AngleAxisd(0.1 * i, Eigen::Vector3d(0.2, 0.3, 1.0).normalized()));
  p.translation() = Eigen::Vector3d(i, 0.5 * i, 0.1);
  return p;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: fuzz_seeds OUT_DIR\n";
    return 2;
  }
  const fs::path out = argv[1];
  const fs::path scratch = out / ".scratch";
  fs::create_directories(scratch);
  try {
    const geometry::PointCloud cloud = smallCloud(5);
    // Clouds: every encoding / version / point format we write, as seed_<n>.<ext> of `target`.
    std::map<std::string, int> counts;
    auto cloudSeed = [&](const std::string& target, const std::string& ext, const io::CloudWriteOptions& o) {
      io::writePointCloud(scratch / ("c." + ext), cloud, o);
      put(out, target, "seed_" + std::to_string(counts[target]++) + "." + ext, slurp(scratch / ("c." + ext)));
    };
    for (bool dbl : {false, true}) {
      io::CloudWriteOptions o;
      o.pcd_ply_double_coordinates = dbl;
      for (auto enc : {io::PcdEncoding::Ascii, io::PcdEncoding::Binary, io::PcdEncoding::BinaryCompressed}) {
        o.pcd_encoding = enc;
        cloudSeed("pcd", "pcd", o);
      }
      for (bool binary : {false, true}) {
        o.ply_binary = binary;
        cloudSeed("ply", "ply", o);
      }
    }
    for (auto [minor, format] : {std::pair{2, 0}, {2, 1}, {2, 2}, {2, 3}, {3, 1}, {4, 6}, {4, 7}, {4, 8}}) {
      io::CloudWriteOptions o;
      o.las_version_minor = minor;
      o.las_point_format = format;
      cloudSeed("las", "las", o);
    }
    // LAZ: every point format, in chunks of 2 points (several chunks in a small file). Formats
    // 6-8 need the layered LAZ items; until they are built the writer refuses them.
    for (auto [minor, format] : {std::pair{2, 0}, {2, 1}, {2, 2}, {2, 3}, {4, 1}, {4, 6}, {4, 7}, {4, 8}}) {
      io::CloudWriteOptions o;
      o.las_version_minor = minor;
      o.las_point_format = format;
      o.laz_chunk_size = format == 3 ? 50000 : 2;
      try {
        cloudSeed("laz", "laz", o);
      } catch (const io::IoError& e) {
        std::cerr << "fuzz_seeds: no LAZ seed of point format " << format << ": " << e.what() << "\n";
      }
    }
    for (auto layout : {io::KittiBinLayout::Xyz, io::KittiBinLayout::XyzIntensity}) {
      io::CloudWriteOptions o;
      o.kitti_layout = layout;
      cloudSeed("kitti_bin", "bin", o);
    }

    // IMU, both forms, two interleaved IMUs in the CSV.
    geometry::ImuStream imu;
    for (int i = 0; i < 6; ++i) {
      geometry::ImuSample s;
      s.t = 0.005 * i;
      s.gyro = Eigen::Vector3d(0.01 * i, -0.02, 0.03);
      s.acc = Eigen::Vector3d(0.1, 0.2, 9.81);
      s.imu_id = i % 2;
      imu.push_back(s);
    }
    io::writeImu(scratch / "imu.csv", imu, io::ImuFormat::HdmappingCsv);
    put(out, "imu", "seed_csv.csv", slurp(scratch / "imu.csv"));
    for (auto& s : imu) s.imu_id = 0;
    io::writeImu(scratch / "imu.txt", imu, io::ImuFormat::PlainWhitespace);
    put(out, "imu", "seed_plain.txt", slurp(scratch / "imu.txt"));

    // Trajectories in every format; KITTI also with a times file.
    geometry::Trajectory trajectory;
    for (int i = 0; i < 4; ++i) trajectory.push_back({0.1 * i + 1.0, poseAt(i)});
    for (auto format : {io::TrajectoryFormat::Tum, io::TrajectoryFormat::Kitti, io::TrajectoryFormat::HdmappingLio,
                        io::TrajectoryFormat::Balm}) {
      io::writeTrajectory(scratch / "t.txt", trajectory, format);
      put(out, "trajectory", std::string("seed_") + io::trajectoryFormatName(format) + ".txt", slurp(scratch / "t.txt"));
    }
    io::writeTrajectory(scratch / "t.txt", trajectory, io::TrajectoryFormat::Kitti);
    put(out, "trajectory", "seed_kitti_times.txt", joined({slurp(scratch / "t.txt"), "0.0\n0.1\n0.2\n0.3\n"}));

    // Scan poses.
    std::vector<io::ScanPose> scan_poses;
    for (int i = 0; i < 3; ++i) scan_poses.push_back({"scan_" + std::to_string(i) + ".laz", poseAt(i)});
    io::writeScanPoses(scratch / "p.reg", scan_poses);
    const std::string reg = slurp(scratch / "p.reg");
    put(out, "scan_poses", "seed.reg", reg);

    // Pose graphs: g2o 2D, 3D with FIX, TORO.
    io::PoseGraphFile g2;
    g2.dimension = 2;
    for (long i = 0; i < 3; ++i) g2.vertices2.push_back({i, geometry::Pose2(i, 0.5 * i, 0.1 * i)});
    for (long i = 0; i + 1 < 3; ++i) g2.edges2.push_back({i, i + 1, geometry::Pose2(1.0, 0.5, 0.1), Eigen::Matrix3d::Identity()});
    g2.fixed.push_back(0);
    io::writePoseGraph(scratch / "g.g2o", g2, io::PoseGraphFormat::G2o);
    put(out, "posegraph", "seed_2d.g2o", slurp(scratch / "g.g2o"));
    g2.fixed.clear();
    io::writePoseGraph(scratch / "g.graph", g2, io::PoseGraphFormat::Toro);
    put(out, "posegraph", "seed_toro.graph", slurp(scratch / "g.graph"));
    io::PoseGraphFile g3;
    g3.dimension = 3;
    for (long i = 0; i < 3; ++i) g3.vertices3.push_back({i, poseAt(static_cast<int>(i))});
    for (long i = 0; i + 1 < 3; ++i) g3.edges3.push_back({i, i + 1, poseAt(1), geometry::Matrix6d::Identity()});
    g3.fixed.push_back(0);
    io::writePoseGraph(scratch / "g3.g2o", g3, io::PoseGraphFormat::G2o);
    put(out, "posegraph", "seed_3d.g2o", slurp(scratch / "g3.g2o"));

    // A session with every part filled in.
    session::Session s;
    s.name = "seed";
    for (int i = 0; i < 3; ++i) {
      session::Scan scan;
      scan.id = i;
      scan.file = "scans/" + std::to_string(i) + ".pcd";
      scan.t_begin = i;
      scan.t_end = i + 0.1;
      scan.sensor_id = "avia";
      scan.initial = poseAt(i);
      scan.odometry = poseAt(i + 1);
      s.scans.push_back(scan);
    }
    s.edges.push_back({0, 1, poseAt(1), geometry::Matrix6d::Identity(), "odometry"});
    session::LoopClosure loop;
    loop.id = 0;
    loop.from = 0;
    loop.to = 2;
    loop.fitness = 0.5;
    loop.method = "icp";
    s.loop_closures.push_back(loop);
    s.imu_file = "imu.csv";
    s.settings["odometry"] = {{"voxel_size", 0.5}};
    put(out, "session_json", "seed.json", session::toJson(s).dump(2));

    // HDMapping: the crafted .mjs of tests/data names initial_poses.reg and poses.reg; a minimal
    // one here names the seed poses.
    const std::string mjs = R"({"Session Settings": {"initial_poses_file_name": "initial_poses.reg",
      "poses_file_name": "poses.reg"}, "laz_file_names": [{"file_name": "scan_0.laz"},
      {"file_name": "scan_1.laz", "fixed_x": true}, {"file_name": "scan_2.laz"}],
      "loop_closure_edges": [{"index_from": 0, "index_to": 2, "px": 1, "w_px": 1}]})";
    put(out, "hdmapping", "seed.mjs", joined({mjs, reg, reg}));

    // Grid map: a PGM and the PNG of the same grid.
    geometry::OccupancyGrid grid(6, 4, 0.05);
    for (int x = 0; x < 6; ++x) grid.at(x, 0) = geometry::Occupancy::Occupied;
    for (int x = 0; x < 6; ++x) grid.at(x, 1) = geometry::Occupancy::Free;
    io::writeGridMap(scratch / "m.yaml", grid);
    std::string yaml = slurp(scratch / "m.yaml");
    const std::string pgm = slurp(scratch / "m.pgm");
    const std::size_t at = yaml.find("m.pgm");
    yaml.replace(at, 5, "map.pgm");
    put(out, "grid_map", "seed_pgm.yaml", joined({yaml, pgm}));

    // ROS: hand-built bags and messages (MapStation writes none).
    for (const auto& [name, bytes] : mapstation::fuzz::rosbag1Seeds()) put(out, "rosbag1", name, bytes);
    for (const auto& [name, bytes] : mapstation::fuzz::rosMessageSeeds()) put(out, "ros_message", name, bytes);
  } catch (const std::exception& e) {
    std::cerr << "fuzz_seeds: " << e.what() << "\n";
    return 1;
  }
  fs::remove_all(scratch);
  return 0;
}
