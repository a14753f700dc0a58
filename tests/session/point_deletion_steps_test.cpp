// Crop edits honoured by the processing steps, not only by export and flatten: odometry, loops,
// align and refine read a scan through session::readScanCloud, so a scan with a cluster of
// outlier points (a person walking with the sensor) that the operator deleted gives the same
// result as the scan recorded without them, and a different one when the cluster stays.
//
// Each case writes three sessions of the same scans: clean (no cluster), crowded (the cluster
// in every scan, no deletion) and cropped (the cluster and a deletion volume around it in each
// scan's own frame). The cluster is appended to the file, so the cropped read is the clean cloud
// point for point (checked), and every step is deterministic for a given input.
#include <gtest/gtest.h>

#include <random>

#include "garage_scan.hpp"
#include "mapstation/io/point_cloud_io.hpp"
#include "mapstation/pipeline/step_registry.hpp"
#include "mapstation/session/command.hpp"
#include "mapstation/session/point_deletions.hpp"
#include "synthetic_lidar_world.hpp"
#include "test_data.hpp"

namespace mapstation::pipeline {
namespace {

using geometry::Pose3;
using session::PoseSet;
using session::Session;

enum class Variant { Clean, Crowded, Cropped };

const char* variantName(Variant v) { return v == Variant::Clean ? "clean" : v == Variant::Crowded ? "crowded" : "cropped"; }

// The person: a dense box of points fixed in the sensor frame (walking along with it), in the
// free space beside the sensor.
struct Cluster {
  Eigen::Vector3d lo, hi;
  std::size_t points = 1500;
};

// A scan to write: its cloud (own frame) and its session record (file set by the writer).
struct ScanSpec {
  geometry::PointCloud cloud;
  session::Scan scan;
};

// The deletion the operator made around the cluster of `scan`: seen from straight above the
// sensor (orthographic, u = x, v = y, depth = -z), the box's outline a little wider than the
// cluster and the depth span its height.
session::PointDeletion clusterDeletion(const Cluster& c, session::ScanId scan) {
  session::PointDeletion d;
  d.scan = scan;
  d.projection = Eigen::Matrix4d::Identity();
  d.projection(2, 2) = -1.0;
  const double m = 0.05;
  d.outline = {{c.lo.x() - m, c.lo.y() - m}, {c.hi.x() + m, c.lo.y() - m}, {c.hi.x() + m, c.hi.y() + m}, {c.lo.x() - m, c.hi.y() + m}};
  d.depth_min = -c.hi.z() - m;
  d.depth_max = -c.lo.z() + m;
  return d;
}

Session writeVariant(const std::string& name, const std::vector<ScanSpec>& specs, const Cluster& cluster, Variant v) {
  Session s;
  s.name = name;
  s.folder = test::freshTempDir(name + "_" + variantName(v));
  std::filesystem::create_directories(s.folder / "scans");
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (const ScanSpec& spec : specs) {
    geometry::PointCloud cloud = spec.cloud;
    if (v != Variant::Clean) {
      const double t_max = cloud.hasTime() ? *std::max_element(cloud.time.begin(), cloud.time.end()) : 0.0;
      for (std::size_t k = 0; k < cluster.points; ++k) {
        const Eigen::Vector3d f(unit(rng), unit(rng), unit(rng));
        cloud.points.push_back(cluster.lo + f.cwiseProduct(cluster.hi - cluster.lo));
        if (cloud.hasTime()) cloud.time.push_back(t_max * unit(rng));
      }
    }
    session::Scan scan = spec.scan;
    scan.file = "scans/scan_" + std::to_string(scan.id) + ".pcd";
    io::writePointCloud(s.folder / scan.file, cloud);
    s.scans.push_back(scan);
    if (v == Variant::Cropped) s.point_deletions.push_back(clusterDeletion(cluster, scan.id));
  }
  session::saveSession(s, s.folder);
  return session::loadSession(s.folder);
}

struct Variants {
  Session clean, crowded, cropped;
};

// The three sessions, and the premise checked: the clean scans have no point in the deletion
// volume, and the cropped session reads exactly the clean points (times with them).
Variants writeVariants(const std::string& name, const std::vector<ScanSpec>& specs, const Cluster& cluster) {
  Variants out{writeVariant(name, specs, cluster, Variant::Clean), writeVariant(name, specs, cluster, Variant::Crowded),
               writeVariant(name, specs, cluster, Variant::Cropped)};
  for (std::size_t i = 0; i < specs.size(); ++i) {
    const geometry::PointCloud clean = io::readPointCloud(out.clean.resolve(out.clean.scans[i].file));
    std::size_t removed = 0;
    const geometry::PointCloud cropped = session::readScanCloud(out.cropped, out.cropped.scans[i], nullptr, &removed);
    EXPECT_EQ(removed, cluster.points) << "scan " << i << ": the volume must hold the cluster and nothing else";
    EXPECT_EQ(cropped.points, clean.points) << "scan " << i;
    EXPECT_EQ(cropped.time, clean.time) << "scan " << i;
    EXPECT_EQ(session::readScanCloud(out.crowded, out.crowded.scans[i]).size(), clean.size() + cluster.points);
  }
  return out;
}

// The step's edit applied to a copy of the session.
Session runStep(const Session& s, const std::string& step, const nlohmann::json& options, StepResult* result_out = nullptr) {
  Progress quiet;
  StepResult result = StepRegistry::standard().create(step, options)->run(s, quiet);
  Session after = s;
  if (result.command) result.command->apply(after);
  if (result_out) *result_out = std::move(result);
  return after;
}

// Largest translation / rotation (radians) between two poses of each scan in a set.
double maxPoseDifference(const Session& a, const Session& b, PoseSet set) {
  double worst = 0.0;
  for (std::size_t i = 0; i < a.scans.size(); ++i) {
    const auto& pa = a.scans[i].pose(set);
    const auto& pb = b.scans[i].pose(set);
    EXPECT_TRUE(pa && pb) << "scan " << i << " has no " << session::poseSetName(set) << " pose";
    if (!pa || !pb) return 1e9;
    const Pose3 d = pa->inverse() * *pb;
    worst = std::max({worst, d.translation().norm(), Eigen::AngleAxisd(d.linear()).angle()});
  }
  return worst;
}

double loopDifference(const session::LoopClosure& a, const session::LoopClosure& b) {
  const Pose3 d = a.measurement.inverse() * b.measurement;
  return std::max({d.translation().norm(), Eigen::AngleAxisd(d.linear()).angle(), std::abs(a.fitness - b.fitness),
                   std::abs(a.inlier_rmse - b.inlier_rmse)});
}

// --- Odometry: moving sweeps of the pillar room with per-point times (deskewed) ---------------

std::vector<ScanSpec> walkScans(int count) {
  test::SpinningLidar lidar;
  lidar.range_noise = 0.005;
  std::mt19937 rng(21);
  std::vector<ScanSpec> out;
  for (int k = 0; k < count; ++k) {
    const auto sweep = test::simulateScan(test::pillarRoom(), lidar, test::roomWalkPose, k * lidar.period, true, rng);
    ScanSpec spec;
    spec.cloud.points = sweep.points;
    spec.cloud.time = sweep.times;
    spec.scan.id = 100 + k;
    spec.scan.t_begin = sweep.end_time - lidar.period;
    spec.scan.t_end = sweep.end_time;
    if (k == 0) spec.scan.initial = sweep.end_pose;
    out.push_back(std::move(spec));
  }
  return out;
}

// Beside the sensor at its height, in the room's free space (the walls are metres away).
Cluster walkCluster() { return {Eigen::Vector3d(0.8, 0.6, -0.6), Eigen::Vector3d(1.2, 1.0, 0.6), 3000}; }

TEST(PointDeletionSteps, OdometryIgnoresDeletedPointsBeforeDeskew) {
  const Variants v = writeVariants("crop_steps_odometry", walkScans(12), walkCluster());
  const nlohmann::json options = {{"preset", "indoor-walking"}};
  StepResult clean_result;
  const Session clean = runStep(v.clean, "odometry", options, &clean_result);
  const Session cropped = runStep(v.cropped, "odometry", options);
  const Session crowded = runStep(v.crowded, "odometry", options);
  ASSERT_GT(clean_result.summary.figures.value("deskewed_scans", 0), 0) << "the sweeps are deskewed: " << clean_result.summary.text;
  EXPECT_LT(maxPoseDifference(clean, cropped, PoseSet::Odometry), 1e-9);
  // Kept, the cluster moves the poses (by about 0.1 mm: the robust kernel rejects most of it),
  // four orders of magnitude over the cropped run's difference.
  EXPECT_GT(maxPoseDifference(clean, crowded, PoseSet::Odometry), 2e-5) << "the cluster moves the odometry when kept";
  // The odometry edges follow the poses.
  ASSERT_EQ(clean.edges.size(), cropped.edges.size());
  for (std::size_t i = 0; i < clean.edges.size(); ++i) {
    EXPECT_TRUE(clean.edges[i].measurement.isApprox(cropped.edges[i].measurement, 1e-12)) << "edge " << i;
  }
}

// --- Refine, loops and align: scans of the simulated garage ----------------------------------

// In front of the sensor at its height, in the garage's free driving space.
Cluster garageCluster() { return {Eigen::Vector3d(1.2, 0.5, -0.2), Eigen::Vector3d(1.6, 0.9, 0.6), 1500}; }

std::vector<ScanSpec> garageScans(const std::vector<double>& times, const std::vector<Pose3>& estimates) {
  std::vector<ScanSpec> out;
  for (std::size_t k = 0; k < times.size(); ++k) {
    ScanSpec spec;
    spec.cloud.points = test::garageScan(test::garageSensorPose(times[k]), 0.01, 100 + k, 2);
    spec.scan.id = 200 + static_cast<session::ScanId>(k);
    spec.scan.t_begin = times[k] - 0.1;
    spec.scan.t_end = times[k];
    spec.scan.odometry = estimates[k];
    out.push_back(std::move(spec));
  }
  return out;
}

TEST(PointDeletionSteps, RefineIgnoresDeletedPoints) {
  const std::vector<double> times = {5.0, 5.4, 5.8, 6.2, 6.6};
  std::vector<Pose3> estimates;
  for (std::size_t k = 0; k < times.size(); ++k) {
    // Every pose but the first off by a few centimetres and a fraction of a degree.
    const Pose3 truth = test::garageSensorPose(times[k]);
    estimates.push_back(k == 0 ? truth : Pose3(truth * test::randomPose(0.4, 0.04, 30 + k)));
  }
  const Variants v = writeVariants("crop_steps_refine", garageScans(times, estimates), garageCluster());
  const nlohmann::json options = {{"threads", 1}, {"quality", false}, {"max_iterations", 6}};
  const Session clean = runStep(v.clean, "refine", options);
  const Session cropped = runStep(v.cropped, "refine", options);
  const Session crowded = runStep(v.crowded, "refine", options);
  EXPECT_LT(maxPoseDifference(clean, cropped, PoseSet::Refined), 1e-9);
  // Kept, the cluster moves the refined poses (by about 0.3 mm; the NDT's robust weights take
  // little of it).
  EXPECT_GT(maxPoseDifference(clean, crowded, PoseSet::Refined), 2e-5) << "the cluster moves the refinement when kept";
}

// Scans at 5, 6, 25, 45 and 46 s of the garage drive, the late ones drifted by 0.4 m and 2 deg:
// one revisit (5/6 s -> 45/46 s), as in loops_step_test.
std::vector<ScanSpec> revisitScans() {
  const std::vector<double> times = {5.0, 6.0, 25.0, 45.0, 46.0};
  const Pose3 drift = test::randomPose(2.0, 0.4, 3);
  std::vector<Pose3> estimates;
  for (double t : times) estimates.push_back(t > 40 ? Pose3(test::garageSensorPose(t) * drift) : test::garageSensorPose(t));
  return garageScans(times, estimates);
}

const session::LoopClosure& onlyLoop(const Session& s, const char* which) {
  EXPECT_EQ(s.loop_closures.size(), 1u) << which;
  static const session::LoopClosure none;
  return s.loop_closures.empty() ? none : s.loop_closures.front();
}

TEST(PointDeletionSteps, LoopsIgnoreDeletedPoints) {
  const Variants v = writeVariants("crop_steps_loops", revisitScans(), garageCluster());
  const nlohmann::json options = {{"search_radius", 6.0}, {"voxel_size", 0.15}, {"correspondence_distances", {2.0, 1.0, 0.3}}};
  StepResult clean_result, cropped_result;
  const Session clean = runStep(v.clean, "loops", options, &clean_result);
  const Session cropped = runStep(v.cropped, "loops", options, &cropped_result);
  const Session crowded = runStep(v.crowded, "loops", options);
  const session::LoopClosure& a = onlyLoop(clean, "clean");
  const session::LoopClosure& b = onlyLoop(cropped, "cropped");
  EXPECT_EQ(a.from, b.from);
  EXPECT_EQ(a.to, b.to);
  EXPECT_EQ(a.status, b.status);
  EXPECT_LT(loopDifference(a, b), 1e-9);
  EXPECT_EQ(clean_result.summary.figures["proposed"], cropped_result.summary.figures["proposed"]);
  // Kept, the cluster (the same in the sensor frame of both scans of the revisit) changes the
  // registration: another measurement and fitness, or no loop at all.
  if (crowded.loop_closures.size() == 1) {
    EXPECT_GT(loopDifference(a, crowded.loop_closures.front()), 1e-3);
  } else {
    EXPECT_NE(crowded.loop_closures.size(), 1u);
  }
}

TEST(PointDeletionSteps, AlignIgnoresDeletedPoints) {
  // A manual loop 5 s -> 45 s with the drifted odometry's guess, aligned on demand.
  const auto with_loop = [](Session s) {
    session::LoopClosure loop;
    loop.id = 9;
    loop.from = 200;
    loop.to = 203;
    loop.measurement = s.scans[0].odometry->inverse() * *s.scans[3].odometry;
    loop.origin = session::LoopOrigin::Manual;
    s.loop_closures.push_back(loop);
    return s;
  };
  const Variants v = writeVariants("crop_steps_align", revisitScans(), garageCluster());
  StepResult clean_result, cropped_result, crowded_result;
  const Session clean = runStep(with_loop(v.clean), "align", {{"loop", 9}}, &clean_result);
  const Session cropped = runStep(with_loop(v.cropped), "align", {{"loop", 9}}, &cropped_result);
  const Session crowded = runStep(with_loop(v.crowded), "align", {{"loop", 9}}, &crowded_result);
  ASSERT_TRUE(clean_result.summary.figures["usable"].get<bool>()) << clean_result.summary.text;
  const session::LoopClosure& a = onlyLoop(clean, "clean");
  const session::LoopClosure& b = onlyLoop(cropped, "cropped");
  EXPECT_LT(loopDifference(a, b), 1e-9);
  EXPECT_EQ(clean_result.summary.figures["inliers"], cropped_result.summary.figures["inliers"]);
  EXPECT_GT(loopDifference(a, onlyLoop(crowded, "crowded")), 1e-3) << crowded_result.summary.text;
}

}  // namespace
}  // namespace mapstation::pipeline
