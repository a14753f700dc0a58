#pragma once
// Test worlds for the refinement: a walled room with pillars sampled as scans from known poses,
// the Avia-like simulated garage (deskewed with the simulator's exact poses, as BALM's keyframes
// are deskewed), pose perturbation and the error against the truth.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "mapstation/geometry/se3.hpp"

namespace mapstation::test {

struct SyntheticScans {
  std::vector<std::vector<Eigen::Vector3d>> scans;  // each in its own frame
  std::vector<geometry::Pose3> truth;               // T_world_scan
};

// `count` scans along a 4 m path in a 12 x 8 x 3 m room with two pillars; points sampled
// uniformly on the visible surfaces (within 10 m), range noise `noise` (metres).
SyntheticScans roomScans(std::size_t count, std::size_t points_per_scan, double noise, std::uint64_t seed);

// Simulated garage drive (Avia-like sensor, the scenario's 2 cm range noise): `count` scans
// `spacing` seconds apart from t = `t0`, every `stride`-th point, each deskewed into its
// end-of-scan frame with the exact poses; truth = T_world_lidar at each scan's end.
SyntheticScans garageScans(std::size_t count, double t0, double spacing, std::size_t stride);

// Every pose but the first moved by a random translation of `translation` metres and a rotation
// of `rotation_deg` degrees about a random axis.
std::vector<geometry::Pose3> perturbed(const std::vector<geometry::Pose3>& poses, double translation,
                                       double rotation_deg, std::uint64_t seed);

struct PoseErrors {
  double translation_rmse = 0.0;  // metres
  double rotation_rmse_deg = 0.0;
  double translation_max = 0.0;
};
// Compared as they are (the first pose is held at the truth, so no alignment is needed).
PoseErrors poseErrors(const std::vector<geometry::Pose3>& estimate, const std::vector<geometry::Pose3>& truth);

}  // namespace mapstation::test
