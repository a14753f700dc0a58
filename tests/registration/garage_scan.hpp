#pragma once
// Test helper: single LiDAR scans of the simulated garage (assets/worlds/garage.json), cast from a
// fixed pose (no motion during the sweep), optionally with Gaussian range noise. Registration
// tests get real structure (pillars, cars, walls) with an exactly known geometry.
#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <vector>

#include "mapstation/geometry/se3.hpp"
#include "mapstation/registration/loop_candidates.hpp"

namespace mapstation::test {

// T_world_sensor at time t of the garage scenario's drive (the sensor on the robot).
geometry::Pose3 garageSensorPose(double t);

// A Mid-360-like frame (about 20k rays) from `T_world_sensor`, points in the sensor frame.
// `every` keeps every n-th ray (to make small clouds fast).
std::vector<Eigen::Vector3d> garageScan(const geometry::Pose3& T_world_sensor, double range_noise_sigma,
                                        std::uint64_t seed, std::size_t every = 1);

// p -> T * p for every point.
std::vector<Eigen::Vector3d> transformed(const geometry::Pose3& T, const std::vector<Eigen::Vector3d>& points);

// Errors of an estimate against the truth: translation (metres) and rotation angle (degrees).
double translationError(const geometry::Pose3& estimate, const geometry::Pose3& truth);
double rotationErrorDeg(const geometry::Pose3& estimate, const geometry::Pose3& truth);

// A random pose with rotation angle `degrees` about a random axis and translation `metres` in a
// random direction.
geometry::Pose3 randomPose(double degrees, double metres, std::uint64_t seed);

// Scans (ids 10..14) at t = 5, 6, 25, 45, 46 s of the garage's figure-eight drive, which crosses
// its own path after about 45 s: the estimate of each late scan (t > 40 s) is
// `late_estimate(truth)`, the others are the truth; `every` thins the rays as garageScan does.
struct GarageRevisitDrive {
  std::vector<registration::LoopScan> scans;
  std::vector<geometry::Pose3> truth;
  std::vector<std::vector<Eigen::Vector3d>> clouds;
};
GarageRevisitDrive garageRevisitDrive(const std::function<geometry::Pose3(const geometry::Pose3&)>& late_estimate,
                                      std::size_t every);

}  // namespace mapstation::test
