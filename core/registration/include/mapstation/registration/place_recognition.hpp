#pragma once
// Place recognition for loop closure when the pose estimates have drifted beyond the loop search
// radius: every scan gets a Scan Context descriptor (scan_context.hpp) of its levelled cloud, and
// each later scan is compared with the earlier scans whose ring keys are nearest, whatever their
// positions. A match carries the yaw between the two scans, from which a guess T_earlier_later is
// built; a bird's-eye overlap search adds its translation, and (by default) a plane-ICP
// registration of the two scans from that guess must pass a fitness gate: with a narrow field of
// view the descriptor alone does not tell a revisit from a look-alike place.
//
// The poses are used only for what drift does not spoil: their roll and pitch (gravity) level each
// cloud, and the relative poses of consecutive scans move a few previous scans into the current
// scan's frame when accumulation is on (narrow field-of-view sensors see a much fuller
// neighbourhood that way). Positions and headings in the world frame are never compared.
//
// Limitations: a symmetric scene (a regular garage, a straight corridor) can match turned by
// 180 deg or shifted along the corridor, and the registration may converge there with a good
// fitness. Two narrow scans whose headings differ by more than ~40 deg rarely register, which
// bounds the recall. The query is a linear ring-key scan (quadratic in the scan count; fine for a
// few thousand scans), and the downsampled scans and structure cells of every scan are kept for
// the run (~50 KB a scan with the default options). Serial.
#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "mapstation/geometry/se3.hpp"
#include "mapstation/registration/loop_candidates.hpp"  // LoopScan
#include "mapstation/registration/register_clouds.hpp"
#include "mapstation/registration/scan_context.hpp"

namespace mapstation::registration {

// Plane ICP at 0.3 m voxels from 2 m correspondences down to 0.5 m: wide enough for the
// guess's residual error (about a metre and a few degrees), fine enough to tell places apart.
RegistrationOptions defaultVerificationRegistration();

struct PlaceRecognitionOptions {
  ScanContextOptions descriptor;
  // Scans closer than this in time (seconds, when both times are known) are never matched: they
  // see the same place trivially and odometry already links them ...
  double min_time_separation = 30.0;
  // ... or in the sequence, when a time is unknown.
  std::size_t min_sequence_separation = 50;
  // Per later scan, the earlier scans with the nearest ring keys get the full column-shift
  // comparison (the paper uses 10 with a k-d tree; a linear scan over a few thousand keys is fast).
  std::size_t ring_key_candidates = 10;
  // Matches above this descriptor distance are dropped (the paper's threshold range is 0.1-0.5
  // for 360 deg scans). On hku_mb_keyframes the true revisits score 0.15-0.30, but so do many
  // look-alike places: the registration check below does the final sorting.
  double max_distance = 0.28;
  // At most this many matches per later scan, the best first.
  std::size_t max_matches_per_scan = 1;
  // Bird's-eye verification of each match below max_distance: the later scan's structure cells
  // (points at least structure_min_height above the descriptor's floor, so not the ground, which
  // overlaps at any offset) turned by the match's yaw, shifted over the translations within
  // overlap_search_radius on an overlap_cell grid; the best share landing on the
  // earlier scan's structure must reach min_overlap. A narrow field of view gives the column
  // comparison few columns, so descriptors of unrelated places often score well; this cheap check
  // only drops the clearly inconsistent ones (along walls, look-alikes overlap as much as
  // revisits), and its best offset is the guess's translation.
  bool verify_overlap = true;
  double overlap_cell = 0.25;            // metres
  double overlap_search_radius = 4.0;    // metres; about the revisits' distances expected
  double min_overlap = 0.1;
  double structure_min_height = 0.5;     // metres above the floor
  // Registration check: the later scan registered onto the earlier one from the guess (single
  // scans, downsampled by registration.voxel_size and kept in memory for the run); a match stays
  // only when it converges with fitness >= min_fitness and inlier RMSE <= max_inlier_rmse, and
  // its guess becomes the registered pose. Measured on hku_mb_keyframes, this is the check that
  // separates revisits from look-alike places (tests/registration/PLACE_RECOGNITION.md). At most
  // max_registrations_per_scan candidates (best descriptor distance first) are registered per
  // later scan, which bounds the cost.
  bool verify_registration = true;
  RegistrationOptions registration = defaultVerificationRegistration();
  // On hku_mb_keyframes true revisits reach 0.55-0.75, corridor-like look-alikes that converge
  // metres off 0.53-0.61.
  double min_fitness = 0.6;
  double max_inlier_rmse = 0.3;  // metres
  std::size_t max_registrations_per_scan = 2;
  // Accumulation: the current scan plus up to `accumulate_scans` previous scans, as long as the
  // path from them to the current scan is at most `accumulate_distance` metres, moved by the
  // relative odometry into the current scan's frame before describing it. 0 = the scan alone.
  // 10 scans / 10 m: a narrow field of view then covers the sides it turned through.
  std::size_t accumulate_scans = 10;
  double accumulate_distance = 10.0;
  // Level each cloud with its pose's roll and pitch (z along the world's z). Off: the scan frame
  // is taken as level (a sensor mounted level on a ground vehicle, or poses without gravity).
  bool level_with_pose = true;

  std::string validate() const;  // "" when valid, else names the field
};

struct PlaceMatch {
  std::size_t earlier = 0, later = 0;  // indices into `scans`
  std::int64_t earlier_id = 0, later_id = 0;
  double distance = 1.0;  // descriptor distance (ScanContextMatch::distance)
  double overlap = 0.0;   // bird's-eye overlap at the guess (0 when verify_overlap is off)
  std::size_t common_columns = 0;  // descriptor columns compared (ScanContextMatch::common_columns)
  double fitness = 0.0;   // of the verifying registration (0 when verify_registration is off)
  double yaw = 0.0;       // radians: heading of the later scan in the earlier scan's levelled frame
  // The later scan's pose in the earlier scan's frame. With verify_registration: the registered
  // pose. Otherwise the descriptor's guess: the yaw about the levelled z axis between the two
  // levelling rotations, and the bird's-eye offset as translation (horizontal, on the
  // overlap_cell grid; zero when verify_overlap is off).
  geometry::Pose3 T_from_to_guess = geometry::Pose3::Identity();
};

struct PlaceRecognitionReport {
  std::size_t scans = 0;
  std::size_t empty_descriptors = 0;  // no point in the descriptor's annulus (never matched)
  std::size_t comparisons = 0;        // full column-shift comparisons
  std::size_t low_overlap = 0;        // below max_distance but refused by the overlap check
  std::size_t registrations = 0;      // verifying registrations run
  std::size_t below_fitness = 0;      // refused by the registration check
  std::size_t matches = 0;
  // query_seconds includes verify_seconds (the overlap and registration checks).
  double loading_seconds = 0.0, describe_seconds = 0.0, query_seconds = 0.0, verify_seconds = 0.0;
  std::string summary() const;  // one line
};

// `load_points(i)` gives the points of scans[i] in its own frame (it may throw io errors); each
// scan is loaded once, in order. The scans must be in acquisition order (accumulation uses the
// previous ones). `progress` (optional) gets a report after each scan is described and queried,
// and a cancel there throws common::Cancelled. Serial and deterministic. Matches come out ordered by later scan, then best
// (lowest descriptor distance) first.
// Throws std::invalid_argument when the options are invalid.
std::vector<PlaceMatch> recognizePlaces(const std::vector<LoopScan>& scans,
                                        const std::function<std::vector<Eigen::Vector3d>(std::size_t)>& load_points,
                                        const PlaceRecognitionOptions& options, PlaceRecognitionReport* report = nullptr,
                                        common::Progress* progress = nullptr);

// The rotation that levels a scan: its pose's rotation without the heading, so that R_world_scan
// = Rz(heading) * levellingRotation(R_world_scan). Points p of the scan levelled: L * p.
Eigen::Matrix3d levellingRotation(const Eigen::Matrix3d& R_world_scan);

}  // namespace mapstation::registration
