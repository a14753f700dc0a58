// The loops step's options: their field table, read from and written to JSON.
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "loops_step.hpp"

namespace mapstation::pipeline {

const options::OptionTable<LoopsStepOptions>& loopsStepOptionTable() {
  using options::option;
  using options::Range;
  using O = LoopsStepOptions;
  static const options::OptionTable<O> table = [] {
    options::OptionTable<O> t("loops", O{});
    const Range non_negative = Range::atLeast(0), share = Range::between(0, 1);
#define MS_AT(member) [](O& o) -> auto& { return o.member; }
    // Candidates (registration::LoopCandidateOptions).
    t.add(option("search_radius", "scans this close by their current poses are loop candidates", "m", Range::positive()),
          MS_AT(candidates.search_radius));
    t.add(option("min_time_separation", "least time between the two scans of a loop", "s", non_negative),
          MS_AT(candidates.min_time_separation));
    t.add(option("min_sequence_separation", "least number of scans between the two scans of a loop"),
          MS_AT(candidates.min_sequence_separation));
    t.add(option("min_path_separation", "least path length between the two scans of a loop", "m", non_negative),
          MS_AT(candidates.min_path_separation));
    t.add(option("max_candidates_per_scan", "candidates kept per scan"), MS_AT(candidates.max_candidates_per_scan));
    t.add(option("nms_seconds", "pairs this close in time are one revisit", "s", non_negative),
          MS_AT(candidates.nms_seconds));
    t.add(option("nms_path_metres", "pairs this close along the path are one revisit", "m", non_negative),
          MS_AT(candidates.nms_path_metres));
    t.add(option("tries_per_revisit", "pairs registered per revisit"), MS_AT(candidates.tries_per_revisit));
    t.add(option("max_loops", "loops proposed per run"), MS_AT(candidates.max_loops));
    t.add(option("submap_path_metres", "path length of the target submap", "m", non_negative),
          MS_AT(candidates.submap_path_metres));
    t.add(option("submap_seconds", "time span of the target submap", "s", non_negative),
          MS_AT(candidates.submap_seconds));
    t.add(option("submap_max_scans", "scans in the target submap at most"), MS_AT(candidates.submap_max_scans));
    t.add(option("source_submap", "register a submap around the source scan too"), MS_AT(candidates.source_submap));
    t.add(option("min_overlap", "overlap at the guess a pair needs to be registered", "", share),
          MS_AT(candidates.min_overlap));
    t.add(option("overlap_distance", "distance within which points count as overlapping", "m", Range::positive()),
          MS_AT(candidates.overlap_distance));
    t.add(option("min_fitness", "registration fitness a candidate needs", "", share), MS_AT(candidates.min_fitness));
    t.add(option("max_inlier_rmse", "inlier RMSE a candidate may have", "m", Range::positive()),
          MS_AT(candidates.max_inlier_rmse));
    // Consistency (registration::LoopConsistencyOptions).
    t.add(option("drift_fraction", "expected odometry drift per path length", "", non_negative),
          MS_AT(consistency.drift_fraction));
    t.add(option("drift_deg_per_m", "expected odometry rotation drift per metre", "deg/m", non_negative),
          MS_AT(consistency.drift_deg_per_m));
    t.add(option("max_drift_fraction", "largest drift per path length a loop may imply", "", non_negative),
          MS_AT(consistency.max_drift_fraction));
    t.add(option("max_drift_deg_per_m", "largest rotation drift per metre a loop may imply", "deg/m", non_negative),
          MS_AT(consistency.max_drift_deg_per_m));
    t.add(option("floor_m", "least translation tolerance of the consistency check", "m", non_negative),
          MS_AT(consistency.floor_m));
    t.add(option("floor_deg", "least rotation tolerance of the consistency check", "deg", non_negative),
          MS_AT(consistency.floor_deg));
    // The step's own.
    t.add(option("auto_accept", "verified loops become accepted (else all stay proposed)"), MS_AT(auto_accept));
    t.add(option("accept_min_fitness", "fitness a verified loop needs to be accepted", "", share),
          MS_AT(accept_min_fitness));
    t.add(option("deskew", "deskew raw sweeps before registration"), MS_AT(deskew));
    t.add(option("place_recognition", "add Scan Context place-recognition matches as candidates"),
          MS_AT(place_recognition));
    // Place recognition (registration::PlaceRecognitionOptions), the object place_recognition_options.
    t.add(option("place_recognition_options.scan_spacing", "describe only scans this far apart along the path (0: all)",
                 "m", non_negative),
          MS_AT(place_recognition_spacing));
    t.add(option("place_recognition_options.max_distance", "largest Scan Context descriptor distance of a match", "",
                 non_negative),
          MS_AT(place_recognition_options.max_distance));
    t.add(option("place_recognition_options.min_time_separation", "least time between matched scans", "s", non_negative),
          MS_AT(place_recognition_options.min_time_separation));
    t.add(option("place_recognition_options.min_sequence_separation", "least number of scans between matched scans"),
          MS_AT(place_recognition_options.min_sequence_separation));
    t.add(option("place_recognition_options.ring_key_candidates", "ring-key neighbours compared in full"),
          MS_AT(place_recognition_options.ring_key_candidates));
    t.add(option("place_recognition_options.max_matches_per_scan", "matches kept per scan"),
          MS_AT(place_recognition_options.max_matches_per_scan));
    t.add(option("place_recognition_options.accumulate_scans", "scans accumulated into one descriptor"),
          MS_AT(place_recognition_options.accumulate_scans));
    t.add(option("place_recognition_options.accumulate_distance", "path length accumulated into one descriptor", "m",
                 non_negative),
          MS_AT(place_recognition_options.accumulate_distance));
    t.add(option("place_recognition_options.level_with_pose", "level each scan with its pose before describing it"),
          MS_AT(place_recognition_options.level_with_pose));
    t.add(option("place_recognition_options.verify_overlap", "check a match's bird's-eye overlap"),
          MS_AT(place_recognition_options.verify_overlap));
    t.add(option("place_recognition_options.min_overlap", "bird's-eye overlap a match needs", "", share),
          MS_AT(place_recognition_options.min_overlap));
    t.add(option("place_recognition_options.overlap_search_radius", "search radius of the overlap check", "m",
                 non_negative),
          MS_AT(place_recognition_options.overlap_search_radius));
    t.add(option("place_recognition_options.verify_registration", "register a match before keeping it"),
          MS_AT(place_recognition_options.verify_registration));
    t.add(option("place_recognition_options.min_fitness", "registration fitness a match needs", "", share),
          MS_AT(place_recognition_options.min_fitness));
    t.add(option("place_recognition_options.max_inlier_rmse", "inlier RMSE a match may have", "m", Range::positive()),
          MS_AT(place_recognition_options.max_inlier_rmse));
    t.add(option("place_recognition_options.max_registrations_per_scan", "matches registered per scan"),
          MS_AT(place_recognition_options.max_registrations_per_scan));
    // Registration (registration::RegistrationOptions).
    t.addNamed(options::choice("method", "registration of a candidate pair", {"icp", "plane-icp", "ndt"}),
               MS_AT(candidates.registration.method), registration::registrationMethodName,
               registration::registrationMethodFromName);
    t.add(option("voxel_size", "voxel downsampling before registration", "m", non_negative),
          MS_AT(candidates.registration.voxel_size));
    t.add(option("min_range", "closer points are dropped", "m", non_negative), MS_AT(candidates.registration.min_range));
    t.add(option("max_range", "farther points are dropped", "m", non_negative), MS_AT(candidates.registration.max_range));
    t.add(option("correspondence_distances", "ICP stages, coarse to fine", "m", Range::positive()),
          MS_AT(candidates.registration.icp.correspondence_distances));
    t.add(option("ndt_resolutions", "NDT cell sizes, coarse to fine", "m", Range::positive()),
          MS_AT(candidates.registration.ndt.resolutions));
    t.add(option("threads", "worker threads (0 = all cores)", "", non_negative), MS_AT(candidates.registration.threads));
#undef MS_AT
    return t;
  }();
  return table;
}

std::string LoopsStepOptions::validate() const {
  if (!(accept_min_fitness >= 0.0 && accept_min_fitness <= 1.0)) return "accept_min_fitness must lie in [0, 1]";
  if (std::string problem = consistency.validate(); !problem.empty()) return problem;
  if (place_recognition) {
    if (!(place_recognition_spacing >= 0.0) || !std::isfinite(place_recognition_spacing)) {
      return "place_recognition_options.scan_spacing must be a finite number >= 0";
    }
    if (std::string problem = place_recognition_options.validate(); !problem.empty()) {
      return "place_recognition_options." + problem;
    }
  }
  return candidates.validate();
}

LoopsStepOptions loopsOptionsFromJson(const nlohmann::json& options) {
  LoopsStepOptions step = loopsStepOptionTable().read(options);
  // The NDT fitness gate is the ICP one, so both methods' fitness means the same thing.
  auto& r = step.candidates.registration;
  r.ndt.inlier_distance = r.icp.correspondence_distances.back();
  if (const std::string problem = step.validate(); !problem.empty()) throw std::invalid_argument("loops options: " + problem);
  return step;
}

nlohmann::json loopsOptionsToJson(const LoopsStepOptions& step) { return loopsStepOptionTable().write(step); }

}  // namespace mapstation::pipeline
