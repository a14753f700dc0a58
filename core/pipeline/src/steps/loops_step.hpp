#pragma once
// The pipeline step "loops": proposes loop-closure candidates (registration::proposeLoopCandidates:
// radius search on the scans' current best poses plus Scan Context place-recognition matches
// (registration::recognizePlaces, when place_recognition is on) and any extra guessed pairs, one per revisit,
// registered against a local submap, capped per session), verifies them (a stricter fitness gate,
// then registration::verifyLoopConsistency against each other, the accepted loops and the
// odometry) and adds them to the session: verified ones `accepted` (origin auto) when auto_accept
// is on, the others `proposed` with the reason, for the operator. Pairs that already have a loop
// of any status, or are the same revisit as one, are never proposed again.
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "mapstation/options/option_table.hpp"
#include "mapstation/pipeline/step.hpp"
#include "mapstation/registration/loop_candidates.hpp"
#include "mapstation/registration/loop_consistency.hpp"
#include "mapstation/registration/place_recognition.hpp"

namespace mapstation::pipeline {

struct LoopsStepOptions {
  registration::LoopCandidateOptions candidates;
  registration::LoopConsistencyOptions consistency;
  // Verified loops become `accepted` (origin auto) so `--batch` closes loops; off, everything
  // stays `proposed` (with its verdict in `reason`) for the operator.
  bool auto_accept = true;
  // Acceptance needs more than proposal (candidates.min_fitness): a loop between the two stays
  // proposed for a look.
  double accept_min_fitness = 0.7;
  // Raw sweeps with per-point times are deskewed with the poses of consecutive scans before
  // registration (as refine and flatten do).
  bool deskew = true;
  // Scan Context place recognition (registration::recognizePlaces) adds its matches as guessed
  // pairs (source "scan-context"): revisits the radius search cannot see because the poses have
  // drifted beyond search_radius. They go through the same submap registration, gates, ranking
  // and consistency check as the radius-search pairs.
  bool place_recognition = true;
  registration::PlaceRecognitionOptions place_recognition_options;
  // Only scans at least this far apart along the path (metres) are described and queried (the
  // first always): at 10 scans a second every scan costs ~85 ms (describing with accumulation,
  // registration checks) for revisits that neighbouring scans see as well. 0: every scan.
  double place_recognition_spacing = 0.5;
  std::string validate() const;  // "" when valid, else names the field
};

// The field table of LoopsStepOptions (the keys below).
const options::OptionTable<LoopsStepOptions>& loopsStepOptionTable();

// Options: search_radius, min_time_separation, min_sequence_separation, min_path_separation,
// max_candidates_per_scan,
// nms_seconds, nms_path_metres, tries_per_revisit, max_loops, submap_path_metres, submap_seconds,
// submap_max_scans, source_submap, min_overlap, overlap_distance, min_fitness, max_inlier_rmse
// (LoopCandidateOptions); drift_fraction, drift_deg_per_m, floor_m, floor_deg
// (LoopConsistencyOptions); auto_accept, accept_min_fitness, deskew; place_recognition (bool) and
// place_recognition_options (an object: scan_spacing (place_recognition_spacing), max_distance, min_time_separation, min_sequence_separation,
// ring_key_candidates, max_matches_per_scan, accumulate_scans, accumulate_distance, level_with_pose,
// verify_overlap, min_overlap, overlap_search_radius, verify_registration, min_fitness,
// max_inlier_rmse, max_registrations_per_scan; PlaceRecognitionOptions); and for the registration: method
// ("icp" | "plane-icp" | "ndt"), voxel_size, min_range, max_range, correspondence_distances
// (array, coarse to fine), ndt_resolutions (array), threads.
// Unknown keys, wrong types and invalid values throw std::invalid_argument naming the key.
LoopsStepOptions loopsOptionsFromJson(const nlohmann::json& options);
nlohmann::json loopsOptionsToJson(const LoopsStepOptions& options);

// The StepFactory of "loops" (throws std::invalid_argument for bad options).
std::unique_ptr<Step> makeLoopsStep(const nlohmann::json& options);

// Extra guessed pairs (besides place recognition, when it is on): the step calls `guess(scans, load)` with the scans it works on (those with
// a pose, in session order; `load(i)` reads scans[i] in its own frame) and registers, gates, ranks
// and verifies the pairs returned (indices into `scans`) like the radius-search pairs.
using GuessedPairSource = std::function<std::vector<registration::GuessedPair>(
    const std::vector<registration::LoopScan>& scans, const registration::LoopCloudLoader& load)>;
std::unique_ptr<Step> makeLoopsStepWithGuesses(const LoopsStepOptions& options, GuessedPairSource guess);

}  // namespace mapstation::pipeline
