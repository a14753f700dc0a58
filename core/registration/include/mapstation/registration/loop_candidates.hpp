#pragma once
// Automatic loop-closure candidates: scan pairs whose current poses are near each other but far
// apart in time (or in the sequence), whose clouds overlap enough at the current relative guess,
// registered from that guess and kept when the fitness passes a gate. The operator then accepts
// or rejects each one; pairs that already have a loop of any status are never proposed again.
#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "mapstation/geometry/se3.hpp"
#include "mapstation/registration/register_clouds.hpp"

namespace mapstation::registration {

struct LoopScan {
  std::int64_t id = 0;
  geometry::Pose3 pose = geometry::Pose3::Identity();  // current best T_world_scan
  double time = 0.0;  // seconds; NaN when unknown (the sequence gap is used instead)
};

struct LoopCandidateOptions {
  // Pairs whose positions lie within this distance (metres) are considered.
  double search_radius = 5.0;
  // ... and at least this far apart in time (seconds, when both times are known) ...
  double min_time_separation = 10.0;
  // ... or in the scan sequence (when a time is unknown).
  std::size_t min_sequence_separation = 50;
  // Per later scan, only the nearest few earlier scans are registered (bounds the work).
  std::size_t max_candidates_per_scan = 2;
  // Overlap check before registering: the share of the later scan's points that have a point of
  // the earlier scan within overlap_distance at the current relative guess.
  double min_overlap = 0.3;
  double overlap_distance = 1.0;
  // Fitness gate after registration (inlier ratio within the final correspondence distance).
  double min_fitness = 0.6;
  double max_inlier_rmse = 0.2;  // metres
  RegistrationOptions registration;

  std::string validate() const;  // "" when valid, else names the field
};

struct LoopCandidate {
  std::int64_t from = 0, to = 0;  // scan ids; from is the earlier scan
  geometry::Pose3 T_from_to = geometry::Pose3::Identity();
  geometry::Matrix6d information = geometry::Matrix6d::Zero();
  double fitness = 0.0, inlier_rmse = 0.0;
  double overlap = 0.0;  // at the guess
  double correction_m = 0.0, correction_deg = 0.0;  // how far registration moved the guess
  std::string method;
};

struct LoopProposalReport {
  std::size_t pairs_in_radius = 0;      // near and far enough apart in time
  std::size_t already_known = 0;        // skipped: a loop of any status exists for the pair
  std::size_t low_overlap = 0;          // skipped before registration
  std::size_t registration_failed = 0;  // not usable (degenerate, too few correspondences, ...)
  std::size_t below_gate = 0;           // fitness or rmse outside the gate
  std::size_t registered = 0;
  std::size_t proposed = 0;
  double registration_seconds = 0.0, loading_seconds = 0.0;
};

// `load_points(i)` gives the points of scans[i] in its own frame (it may throw io errors).
// `progress(fraction)` is called between pairs; it may throw to cancel. `known_pairs` holds
// (min id, max id) of every existing loop. Candidates come out ordered by (to, from).
std::vector<LoopCandidate> proposeLoopCandidates(
    const std::vector<LoopScan>& scans, const std::function<std::vector<Eigen::Vector3d>(std::size_t)>& load_points,
    const std::set<std::pair<std::int64_t, std::int64_t>>& known_pairs, const LoopCandidateOptions& options,
    LoopProposalReport* report = nullptr, const std::function<void(double)>& progress = {});

}  // namespace mapstation::registration
