#pragma once
// The pipeline step "loops": proposes loop-closure candidates (registration::proposeLoopCandidates)
// from the scans' current best poses and adds them to the session as `proposed` loops with their
// fitness, information and method, for the operator to accept or reject. Pairs that already have a
// loop of any status (proposed, accepted, rejected; auto or manual) are never proposed again.
#include <memory>
#include <nlohmann/json.hpp>

#include "mapstation/pipeline/step.hpp"
#include "mapstation/registration/loop_candidates.hpp"

namespace mapstation::pipeline {

// Options: search_radius, min_time_separation, min_sequence_separation, max_candidates_per_scan,
// min_overlap, overlap_distance, min_fitness, max_inlier_rmse (LoopCandidateOptions), and for the
// registration: method ("icp" | "plane-icp" | "ndt"), voxel_size, min_range, max_range,
// correspondence_distances (array, coarse to fine), ndt_resolutions (array), threads.
// Unknown keys, wrong types and invalid values throw std::invalid_argument naming the key.
registration::LoopCandidateOptions loopsOptionsFromJson(const nlohmann::json& options);
nlohmann::json loopsOptionsToJson(const registration::LoopCandidateOptions& options);

// The StepFactory of "loops" (throws std::invalid_argument for bad options).
std::unique_ptr<Step> makeLoopsStep(const nlohmann::json& options);

}  // namespace mapstation::pipeline
