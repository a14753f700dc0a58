#pragma once
// The pipeline step "refine": multiview NDT over all scans (refine::refinePoses), writing the
// Refined pose of every scan. The poses it starts from, by default ("from": "auto"): the first
// complete set of optimized -> odometry -> initial, so a second run refines the pose graph's
// result again rather than its own earlier output; only a session that has nothing but refined
// poses is refined from those. The other sets stay in the session for comparison (and the step is
// one undo).
// Besides the point terms it adds relative-pose priors between consecutive scans in session order
// ("priors": "poses" = measured from the starting poses with the sigmas below, "edges" = the
// session's odometry edges with their information, "none") and the accepted loop closures
// (their measurement and information), and it reports the map's sharpness before and after
// (mean map entropy, plane thickness) and the pose change per scan.
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "mapstation/options/option_table.hpp"
#include "mapstation/pipeline/step.hpp"
#include "mapstation/refine/refine_options.hpp"

namespace mapstation::pipeline {

struct RefineStepOptions {
  refine::RefineOptions refine;
  // Each scan is voxel-downsampled (centroids) before the refinement; 0 keeps every point. Ten
  // centimetres keep about a third of BALM's points and several per 0.3 m bucket and scan.
  double scan_voxel_size = 0.1;
  // Raw scans are motion-distorted: each point is first moved to the scan-end frame by constant
  // velocity between the previous scan's pose and this one (when the scans are consecutive and
  // have per-point times). Without it the refinement fits the distortion and moves good poses.
  bool deskew = true;
  std::string from = "auto";     // auto | optimized | odometry | initial | refined
  std::string priors = "poses";  // poses | edges | none
  double prior_translation_sigma = 0.1;   // metres, for "poses"
  double prior_rotation_sigma_deg = 1.0;  // degrees, for "poses"
  double edge_information_scale = 1.0;    // for "edges"
  bool loop_closures = true;              // accepted loops as priors
  double loop_information_scale = 1.0;
  bool quality = true;  // measure MME and plane thickness before and after

  std::string validate() const;  // empty when valid
};

// The field table: every option above by name, the refine fields flat beside them.
const options::OptionTable<RefineStepOptions>& refineStepOptionTable();

// Reads the options object (every field above by name, the refine fields flat beside them:
// bucket_size, partition_size, min_points_per_bucket, min_scans_per_bucket, eigenvalue_ratio,
// min_variance, cauchy_scale, max_iterations, initial_lambda, max_lambda_retries,
// convergence_translation, convergence_rotation, threads). Unknown keys, wrong types and invalid
// values throw std::invalid_argument naming the key.
RefineStepOptions refineStepOptionsFromJson(const nlohmann::json& options);
nlohmann::json refineStepOptionsToJson(const RefineStepOptions& options);

// The StepFactory of "refine".
std::unique_ptr<Step> makeRefineStep(const nlohmann::json& options);

}  // namespace mapstation::pipeline
