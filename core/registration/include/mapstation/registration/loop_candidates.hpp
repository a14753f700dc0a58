#pragma once
// Automatic loop-closure candidates. Pairs come from two places: scans whose current poses lie
// within a search radius but far apart in time (or sequence), and extra pairs with their own
// initial guesses (place recognition, see GuessedPair). All of them go the same way:
//   1. pairs of a loop that exists already, or of the same revisit as one (see loop_ranking.hpp),
//      are dropped: a rejected pair is never proposed again, nor a near-duplicate of it;
//   2. overlap check at the guess against a local submap of the earlier scan (loop_submap.hpp);
//   3. non-maximum suppression before registering: per revisit of a place only the
//      `tries_per_revisit` pairs with the largest overlap are registered (the nearest pair is not
//      the one that sees most in common when a narrow field of view revisits from elsewhere);
//   4. the later scan is registered against that submap; then the fitness / RMSE gate;
//   5. ranked by score, one pair per revisit is kept, and at most `max_loops` loops per session
//      (the existing accepted and proposed ones count).
// Verification (consistency across loops and odometry) is loop_consistency.hpp's.
#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "mapstation/common/progress.hpp"
#include "mapstation/geometry/se3.hpp"
#include "mapstation/registration/register_clouds.hpp"

namespace mapstation::registration {

struct LoopScan {
  std::int64_t id = 0;
  geometry::Pose3 pose = geometry::Pose3::Identity();  // current best T_world_scan
  double time = 0.0;  // seconds; NaN when unknown (the sequence gap is used instead)
};

// An extra candidate pair with its own initial guess, e.g. from a place-recognition descriptor
// whose match lies beyond the search radius. Indices into the scans given to the proposal.
struct GuessedPair {
  std::size_t earlier = 0, later = 0;                                // earlier < later
  geometry::Pose3 T_from_to_guess = geometry::Pose3::Identity();  // T_earlier_later
  std::string source;  // tag kept on the candidate, e.g. "scan-context"
};

// A loop the session has already (any status), by scan ids.
struct KnownLoop {
  std::int64_t from = 0, to = 0;
  bool rejected = false;  // rejected ones do not count against max_loops
};

struct LoopCandidateOptions {
  // Pairs whose positions lie within this distance (metres) are considered.
  double search_radius = 5.0;
  // ... and at least this far apart in time (seconds, when both times are known) ...
  double min_time_separation = 10.0;
  // ... or in the scan sequence (when a time is unknown).
  std::size_t min_sequence_separation = 50;
  // ... and at least this much driven path (metres) apart: a slow walker is within the radius of
  // where it was 10 s ago without closing any loop (hku_mb_keyframes: 16 such "loops", 0.2-5.9 m
  // of path apart). 0 turns it off.
  double min_path_separation = 10.0;
  // Per later scan, only the nearest few earlier scans are considered (bounds the work).
  std::size_t max_candidates_per_scan = 2;
  // Two pairs are the same revisit of a place when both their earlier scans and both their later
  // scans lie within nms_seconds or nms_path_metres of driven path of each other: one loop per
  // revisit is enough for the pose graph, more only cost the operator time.
  double nms_seconds = 5.0;
  double nms_path_metres = 3.0;
  // Registrations tried per revisit (the largest overlaps first) before the revisit is given up.
  std::size_t tries_per_revisit = 3;
  // At most this many loops per session, accepted and proposed ones already there included; the
  // best-scored new ones are kept.
  std::size_t max_loops = 100;
  // Local submap of the target: its neighbours within submap_path_metres of driven path (and
  // submap_seconds), at most submap_max_scans scans (1 = the single scan, as before).
  double submap_path_metres = 3.0;
  double submap_seconds = 5.0;
  std::size_t submap_max_scans = 7;
  // The later scan is registered as a submap too (its neighbours, the same way). Off: on the
  // simulated garage with a Livox Avia (70 deg field of view) crossing its path at 76 deg it lowered
  // the overlap share (0.14 -> 0.10) and registration failed; it may help 360 deg sensors.
  bool source_submap = false;
  // Overlap check before registering: the share of the later scan's points that have a point of
  // the earlier scan's submap within overlap_distance at the guess.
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
  std::size_t earlier = 0, later = 0;  // indices into the scans given
  geometry::Pose3 T_from_to = geometry::Pose3::Identity();
  geometry::Matrix6d information = geometry::Matrix6d::Zero();
  double fitness = 0.0, inlier_rmse = 0.0;
  double score = 0.0;    // fitness * (1 - inlier_rmse / (2 max_inlier_rmse)), in [0, 1]; ranks
  double overlap = 0.0;  // at the guess
  double correction_m = 0.0, correction_deg = 0.0;  // how far registration moved the guess
  std::size_t submap_scans = 1;                     // scans in the target submap
  std::string method;
  std::string source = "radius";  // "radius" or the GuessedPair's tag
};

struct LoopProposalReport {
  std::size_t pairs_in_radius = 0;      // near, and far enough apart in time and path
  std::size_t guessed_pairs = 0;        // extra pairs given
  std::size_t already_known = 0;        // skipped: a loop of any status exists for the pair
  std::size_t near_known = 0;           // skipped: same revisit as an existing loop
  std::size_t near_rejected = 0;        // ... of which a rejected one
  std::size_t suppressed = 0;           // not registered: other tries of the same revisit first
  std::size_t low_overlap = 0;          // skipped before registration
  std::size_t registration_failed = 0;  // not usable (degenerate, too few correspondences, ...)
  std::size_t below_gate = 0;           // fitness or rmse outside the gate
  std::size_t registered = 0;
  std::size_t same_revisit = 0;         // passed the gate but a better pair of its revisit won
  std::size_t over_cap = 0;             // passed but beyond max_loops
  std::size_t proposed = 0;
  double registration_seconds = 0.0, loading_seconds = 0.0, submap_seconds = 0.0;
};

using LoopCloudLoader = std::function<std::vector<Eigen::Vector3d>(std::size_t)>;

// `load_points(i)` gives the points of scans[i] in its own frame (it may throw io errors).
// `progress` (optional) gets a report between pairs, and a cancel there throws common::Cancelled. `known` are the
// session's loops, `guessed` extra pairs (validated: bad indices throw std::invalid_argument).
// Candidates come out ordered by (to, from).
std::vector<LoopCandidate> proposeLoopCandidates(const std::vector<LoopScan>& scans, const LoopCloudLoader& load_points,
                                                 const std::vector<KnownLoop>& known, const LoopCandidateOptions& options,
                                                 LoopProposalReport* report = nullptr,
                                                 common::Progress* progress = nullptr,
                                                 const std::vector<GuessedPair>& guessed = {});

}  // namespace mapstation::registration
