#pragma once
// A session with every field set, shared by the session tests.
#include <cmath>

#include "mapstation/session/session.hpp"

namespace mapstation::session::test {

inline Pose3 samplePose(double a, double x) {
  return geometry::poseFromRodrigues(Eigen::Vector3d(x, -2.0 * x, 0.5), Eigen::Vector3d(0.1 * a, -0.2, a));
}

inline Matrix6d sampleInformation(double scale) {
  Matrix6d m = Matrix6d::Identity() * scale;
  m(0, 1) = m(1, 0) = 0.25 * scale;  // off-diagonal terms survive the upper-triangle storage
  m(3, 5) = m(5, 3) = -0.125 * scale;
  return m;
}

// Every field differs from its default; values are not round numbers so precision loss shows.
inline Session fullSession() {
  Session s;
  s.name = "full session";
  for (int i = 0; i < 4; ++i) {
    Scan scan;
    scan.id = 10 + i;
    scan.file = "scans/scan" + std::to_string(i) + ".pcd";
    scan.sensor_id = i % 2 ? "os0-left" : "os0-right";
    if (i != 2) {
      scan.t_begin = 1630577758.569490 + 0.5 * i;
      scan.t_end = scan.t_begin + 0.1 / 3.0;
    }
    scan.initial = samplePose(0.3 * i + 0.1, 1.0 / 7.0 * i);
    if (i > 0) scan.odometry = samplePose(0.31 * i, 0.7 * i);
    if (i > 1) scan.optimized = samplePose(0.29 * i, 0.69 * i);
    if (i == 3) scan.refined = samplePose(0.295 * i, 0.695 * i);
    s.scans.push_back(scan);
  }
  s.imu_file = "imu.csv";
  s.grid_map = "maps/grid.yaml";
  s.plan = "plans/coverage.csv";
  s.edges.push_back({10, 11, samplePose(0.05, 0.5), sampleInformation(100.0), "odometry"});
  s.edges.push_back({11, 12, samplePose(-0.05, 0.45), sampleInformation(90.5), "imu"});
  LoopClosure a;
  a.id = 3;
  a.from = 10;
  a.to = 13;
  a.measurement = samplePose(0.01, 0.02);
  a.information = sampleInformation(1234.5);
  a.status = LoopStatus::Accepted;
  a.origin = LoopOrigin::Manual;
  a.fitness = 0.8125;
  a.inlier_rmse = 0.0421;
  a.method = "plane-icp";
  LoopClosure b = a;
  b.id = 7;
  b.from = 11;
  b.status = LoopStatus::Rejected;
  b.origin = LoopOrigin::Auto;
  b.method = "ndt";
  b.score = 0.6875;
  b.reason = "inconsistent with 2 of 3 loops";
  LoopClosure c = a;
  c.id = 8;
  c.to = 12;
  c.status = LoopStatus::Proposed;
  c.score = 0.71875;
  c.verified = true;
  c.reason = "consistent with 2 loops";
  s.loop_closures = {a, b, c};
  s.settings = {{"odometry", {{"voxel_size", 0.5}, {"max_iterations", 30}, {"robust", "huber"}}},
                {"posegraph", {{"fixed", {10}}, {"nested", {{"deep", {1, 2, 3}}}}}}};
  return s;
}

}  // namespace mapstation::session::test
