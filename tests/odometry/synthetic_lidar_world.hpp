#pragma once
// Test helper: a simple analytic world (a box room or corridor with round pillars) and a spinning
// LiDAR that ray-casts it exactly, optionally while moving during the sweep (motion distortion).
// Gives the odometry tests scans with a known trajectory and no other error than the noise asked for.
#include <Eigen/Core>
#include <functional>
#include <random>
#include <vector>

#include "mapstation/geometry/se3.hpp"

namespace mapstation::test {

struct Pillar {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  double radius = 0.3;  // vertical cylinder from floor to ceiling
};

struct BoxWorld {
  Eigen::Vector3d min_corner = Eigen::Vector3d(-10, -7, 0);
  Eigen::Vector3d max_corner = Eigen::Vector3d(10, 7, 4);
  std::vector<Pillar> pillars;
};

// A 20 m x 14 m x 4 m room with four pillars placed without symmetry.
BoxWorld pillarRoom();
// A corridor `length` long (along x from 0), 6 m wide, 3 m high, with pillars along both walls at
// irregular spacing so the direction along it stays observable.
BoxWorld pillarCorridor(double length, unsigned seed);

// Distance from `origin` (inside the world) along the unit `direction` to the first surface.
double castRay(const BoxWorld& world, const Eigen::Vector3d& origin, const Eigen::Vector3d& direction);

struct SpinningLidar {
  int rings = 32;
  double min_elevation_deg = -30.0, max_elevation_deg = 30.0;
  int columns = 720;      // azimuth steps per revolution
  double period = 0.1;    // seconds per revolution
  double max_range = 40.0;
  double range_noise = 0.0;  // standard deviation (metres)
};

struct SimulatedScan {
  std::vector<Eigen::Vector3d> points;  // sensor frame at each point's own time
  std::vector<double> times;            // offsets from the scan start (seconds)
  double end_time = 0.0;                // absolute time of the last column
  geometry::Pose3 end_pose = geometry::Pose3::Identity();  // ground truth T_world_sensor then
};

using PoseAt = std::function<geometry::Pose3(double)>;

// Sweeps one revolution starting at `start_time`. With `moving` each column is cast from the pose
// at its own time (distorted, as a real spinning sensor); otherwise all from the end pose.
SimulatedScan simulateScan(const BoxWorld& world, const SpinningLidar& lidar, const PoseAt& pose_at, double start_time,
                           bool moving, std::mt19937& rng);

// A smooth walk through pillarRoom(): starts at rest, accelerates over the first second, then
// about 1 m/s with a yaw rate up to ~0.5 rad/s and small roll/pitch sway.
geometry::Pose3 roomWalkPose(double t);

// Errors between two poses: translation (metres) and rotation angle (degrees).
struct PoseError {
  double translation = 0.0;
  double rotation_deg = 0.0;
};
PoseError poseError(const geometry::Pose3& estimate, const geometry::Pose3& truth);

}  // namespace mapstation::test
