#include "real_pairs.hpp"

#include <cmath>
#include <random>
#include <stdexcept>

#include "mapstation/geometry/rotation.hpp"
#include "mapstation/io/point_cloud_io.hpp"
#include "mapstation/io/trajectory_io.hpp"

namespace mapstation::test {
namespace fs = std::filesystem;
using geometry::Pose3;

namespace {

constexpr double kDeg = M_PI / 180.0;

std::vector<Eigen::Vector3d> readPoints(const fs::path& file) {
  if (!fs::exists(file)) throw std::runtime_error(file.string() + ": not found");
  io::CloudReadOptions options;
  if (file.extension() == ".bin") options.kitti_layout = io::KittiBinLayout::Xyz;  // gtsam_points: x y z only
  return io::readPointCloud(file, options).points;
}

void describe(RealPair& p) {
  p.distance_m = p.reference.translation().norm();
  p.rotation_deg = geometry::rotationAngle(p.reference.linear()) / kDeg;
}

Pose3 pose(const Eigen::Matrix<double, 3, 4>& m) {
  Pose3 T = Pose3::Identity();
  T.linear() = m.leftCols<3>();
  T.translation() = m.col(3);
  return geometry::orthonormalized(T);
}

// A unit vector from two uniform numbers in [0, 1) (uniform on the sphere).
Eigen::Vector3d direction(double u, double v) {
  const double z = 2.0 * u - 1.0, phi = 2.0 * M_PI * v, r = std::sqrt(std::max(0.0, 1.0 - z * z));
  return {r * std::cos(phi), r * std::sin(phi), z};
}

}  // namespace

// The consensus of the registrations from identity on 0.25 m voxels: PCL's point-to-plane ICP
// (1.5 -> 0.5 m), which lies between PCL GICP (0.33 cm, 0.03 deg from it) and our point-to-plane ICP
// (0.05 cm); registration_convergence_bench prints all three. The KITTI GT lies 17 cm further
// forward (see the data README).
Pose3 kittiConsensus() {
  Eigen::Matrix<double, 3, 4> m;
  m << 0.999994, -0.003097, -0.001241, 0.687398,  //
      0.003093, 0.999992, -0.002552, 0.001647,    //
      0.001249, 0.002548, 0.999996, 0.008948;
  return pose(m);
}

Pose3 kittiGroundTruth() {
  Eigen::Matrix<double, 3, 4> m;
  m << 0.999997, -0.002061, -0.001173, 0.858768,  //
      0.002061, 0.999998, 0.000512, 0.046516,     //
      0.001172, -0.000514, 0.999999, 0.022240;
  return pose(m);
}

RealPair kittiPair(const fs::path& lidar_dir) {
  const fs::path dir = lidar_dir / "gtsam_points" / "kitti_00";
  RealPair p;
  p.name = "kitti_00 1->0";
  p.kind = "kitti";
  p.source = readPoints(dir / "000001.bin");
  p.target = readPoints(dir / "000000.bin");
  p.reference = kittiConsensus();
  describe(p);
  return p;
}

std::vector<RealPair> balmPairs(const fs::path& lidar_dir, const std::vector<int>& firsts, int gap) {
  const fs::path dir = lidar_dir / "balm_realworld_30_59";
  const geometry::Trajectory poses = io::readBalmPoses(dir / "alidarPose.csv");
  std::vector<RealPair> pairs;
  for (int k : firsts) {
    const int s = k + gap;
    if (k < 30 || s > 59 || s >= static_cast<int>(poses.size())) {
      throw std::runtime_error("balm pair " + std::to_string(s) + "->" + std::to_string(k) + " is outside scans 30-59");
    }
    RealPair p;
    p.name = "balm " + std::to_string(s) + "->" + std::to_string(k);
    p.kind = gap == 1 ? "balm consecutive" : "balm gap " + std::to_string(gap);
    p.source = readPoints(dir / ("full" + std::to_string(s) + ".pcd"));
    p.target = readPoints(dir / ("full" + std::to_string(k) + ".pcd"));
    p.reference = poses[static_cast<std::size_t>(k)].pose.inverse() * poses[static_cast<std::size_t>(s)].pose;
    describe(p);
    pairs.push_back(std::move(p));
  }
  return pairs;
}

std::vector<RealPair> hkuPairs(const fs::path& lidar_dir, const std::vector<int>& starts, double min_m, double max_m,
                               double max_deg) {
  const fs::path dir = lidar_dir / "hku_mb_keyframes";
  const geometry::Trajectory poses = io::readTrajectory(dir / "optimized_poses.txt", io::TrajectoryFormat::Kitti);
  std::vector<RealPair> pairs;
  for (int k : starts) {
    for (std::size_t s = static_cast<std::size_t>(k) + 1; s < poses.size(); ++s) {
      const Pose3 rel = poses[static_cast<std::size_t>(k)].pose.inverse() * poses[s].pose;
      const double d = rel.translation().norm();
      if (d < min_m) continue;
      if (d > max_m || geometry::rotationAngle(rel.linear()) / kDeg > max_deg) break;
      char name[64];
      std::snprintf(name, sizeof name, "hku %zu->%d", s, k);
      char file_s[32], file_t[32];
      std::snprintf(file_s, sizeof file_s, "%06zu.pcd", s);
      std::snprintf(file_t, sizeof file_t, "%06d.pcd", k);
      RealPair p;
      p.name = name;
      p.kind = "hku 3-10 m";
      p.source = readPoints(dir / "Scans" / file_s);
      p.target = readPoints(dir / "Scans" / file_t);
      p.reference = rel;
      describe(p);
      pairs.push_back(std::move(p));
      break;
    }
  }
  return pairs;
}

Pose3 perturbation(double metres, double degrees, std::uint32_t seed) {
  std::mt19937 rng(seed);
  // Raw 32-bit draws (std::uniform_real_distribution may differ between standard libraries).
  const auto uniform = [&] { return static_cast<double>(rng()) / 4294967296.0; };
  const Eigen::Vector3d t = metres * direction(uniform(), uniform());
  const Eigen::Vector3d axis = direction(uniform(), uniform());
  Pose3 T = Pose3::Identity();
  T.linear() = Eigen::AngleAxisd(degrees * kDeg, axis).toRotationMatrix();
  T.translation() = t;
  return T;
}

PoseError poseError(const Pose3& estimate, const Pose3& reference) {
  const Pose3 d = reference.inverse() * estimate;
  return {100.0 * d.translation().norm(), geometry::rotationAngle(d.linear()) / kDeg};
}

}  // namespace mapstation::test
