#pragma once
// Real scan pairs with a reference T_target_source, shared by the convergence test and the
// convergence benchmark (tests/registration), and the perturbed initial guesses they start from.
//  - gtsam_points/kitti_00: KITTI 00 frames 1 -> 0 (Velodyne HDL-64E, 0.7 m apart). Its README
//    doubts the KITTI ground truth (every registration lands ~17 cm short of it), so the
//    reference is the consensus of the registrations (kKittiConsensus below), not KITTI's GT.
//  - balm_realworld_30_59: keyframes k+g onto k, reference = the LIO poses of alidarPose.csv.
//  - hku_mb_keyframes: Livox keyframes 3-10 m apart, reference = optimized_poses.txt (SC-PGO).
// Neither LIO pose set is ground truth: they are consistent to about 1-2 cm (their READMEs).
#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "mapstation/geometry/se3.hpp"

namespace mapstation::test {

struct RealPair {
  std::string name;  // "kitti_00 1->0", "balm 31->30", "hku 120->104"
  std::string kind;  // "kitti", "balm consecutive", "balm 3-6 m", "hku 3-10 m"
  std::vector<Eigen::Vector3d> source, target;
  geometry::Pose3 reference = geometry::Pose3::Identity();  // T_target_source
  double distance_m = 0.0;                                  // |translation| of the reference
  double rotation_deg = 0.0;
};

// KITTI 00 frames 1 -> 0 with the consensus reference. Throws std::runtime_error when missing.
RealPair kittiPair(const std::filesystem::path& lidar_dir);
// The KITTI GT of the gtsam_points README (for the report only: doubted there).
geometry::Pose3 kittiGroundTruth();

// BALM keyframes: `first + gap` onto `first` for each first in `firsts`.
std::vector<RealPair> balmPairs(const std::filesystem::path& lidar_dir, const std::vector<int>& firsts, int gap);

// hku_mb_keyframes: from each of `starts`, the first later scan at least `min_m` away (and within
// `max_m`, turned by at most `max_deg`), onto the start scan. Starts without such a scan are skipped.
std::vector<RealPair> hkuPairs(const std::filesystem::path& lidar_dir, const std::vector<int>& starts, double min_m,
                               double max_m, double max_deg);

// A perturbation of `metres` and `degrees`: translation and rotation axis in seeded random
// directions (the same for a seed on every machine). The guess is reference * perturbation.
geometry::Pose3 perturbation(double metres, double degrees, std::uint32_t seed);

struct PoseError {
  double cm = 0.0, deg = 0.0;
};
PoseError poseError(const geometry::Pose3& estimate, const geometry::Pose3& reference);

}  // namespace mapstation::test
