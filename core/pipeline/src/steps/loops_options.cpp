// The loops step's options from and to JSON (loopsOptionsFromJson / loopsOptionsToJson).
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "loops_step.hpp"

namespace mapstation::pipeline {
namespace {

double numberOption(const std::string& key, const nlohmann::json& value) {
  if (!value.is_number()) throw std::invalid_argument("loops option " + key + " must be a number");
  return value.get<double>();
}

std::size_t countOption(const std::string& key, const nlohmann::json& value) {
  if (!value.is_number_integer() || value.get<long long>() < 0) {
    throw std::invalid_argument("loops option " + key + " must be a non-negative integer");
  }
  return value.get<std::size_t>();
}

std::vector<double> listOption(const std::string& key, const nlohmann::json& value) {
  if (!value.is_array() || value.empty()) throw std::invalid_argument("loops option " + key + " must be a non-empty array of numbers");
  std::vector<double> out;
  for (const auto& v : value) out.push_back(numberOption(key, v));
  return out;
}

bool boolOption(const std::string& key, const nlohmann::json& value) {
  if (!value.is_boolean()) throw std::invalid_argument("loops option " + key + " must be true or false");
  return value.get<bool>();
}

void placeRecognitionFromJson(const nlohmann::json& options, LoopsStepOptions& step) {
  if (!options.is_object()) throw std::invalid_argument("loops option place_recognition_options must be a JSON object");
  registration::PlaceRecognitionOptions& p = step.place_recognition_options;
  for (const auto& [name, value] : options.items()) {
    const std::string key = "place_recognition_options." + name;
    if (name == "scan_spacing") step.place_recognition_spacing = numberOption(key, value);
    else if (name == "max_distance") p.max_distance = numberOption(key, value);
    else if (name == "min_time_separation") p.min_time_separation = numberOption(key, value);
    else if (name == "min_sequence_separation") p.min_sequence_separation = countOption(key, value);
    else if (name == "ring_key_candidates") p.ring_key_candidates = countOption(key, value);
    else if (name == "max_matches_per_scan") p.max_matches_per_scan = countOption(key, value);
    else if (name == "accumulate_scans") p.accumulate_scans = countOption(key, value);
    else if (name == "accumulate_distance") p.accumulate_distance = numberOption(key, value);
    else if (name == "level_with_pose") p.level_with_pose = boolOption(key, value);
    else if (name == "verify_overlap") p.verify_overlap = boolOption(key, value);
    else if (name == "min_overlap") p.min_overlap = numberOption(key, value);
    else if (name == "overlap_search_radius") p.overlap_search_radius = numberOption(key, value);
    else if (name == "verify_registration") p.verify_registration = boolOption(key, value);
    else if (name == "min_fitness") p.min_fitness = numberOption(key, value);
    else if (name == "max_inlier_rmse") p.max_inlier_rmse = numberOption(key, value);
    else if (name == "max_registrations_per_scan") p.max_registrations_per_scan = countOption(key, value);
    else throw std::invalid_argument("unknown loops option '" + key + "'");
  }
}

nlohmann::json placeRecognitionToJson(const LoopsStepOptions& step) {
  const registration::PlaceRecognitionOptions& p = step.place_recognition_options;
  return {
      {"scan_spacing", step.place_recognition_spacing},
      {"max_distance", p.max_distance},
      {"min_time_separation", p.min_time_separation},
      {"min_sequence_separation", p.min_sequence_separation},
      {"ring_key_candidates", p.ring_key_candidates},
      {"max_matches_per_scan", p.max_matches_per_scan},
      {"accumulate_scans", p.accumulate_scans},
      {"accumulate_distance", p.accumulate_distance},
      {"level_with_pose", p.level_with_pose},
      {"verify_overlap", p.verify_overlap},
      {"min_overlap", p.min_overlap},
      {"overlap_search_radius", p.overlap_search_radius},
      {"verify_registration", p.verify_registration},
      {"min_fitness", p.min_fitness},
      {"max_inlier_rmse", p.max_inlier_rmse},
      {"max_registrations_per_scan", p.max_registrations_per_scan},
  };
}

}  // namespace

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
  if (!options.is_null() && !options.is_object()) throw std::invalid_argument("loops options must be a JSON object");
  LoopsStepOptions step;
  auto& o = step.candidates;
  auto& v = step.consistency;
  auto& r = o.registration;
  if (options.is_object()) {
    for (const auto& [key, value] : options.items()) {
      if (key == "search_radius") o.search_radius = numberOption(key, value);
      else if (key == "min_time_separation") o.min_time_separation = numberOption(key, value);
      else if (key == "min_sequence_separation") o.min_sequence_separation = countOption(key, value);
      else if (key == "min_path_separation") o.min_path_separation = numberOption(key, value);
      else if (key == "max_candidates_per_scan") o.max_candidates_per_scan = countOption(key, value);
      else if (key == "nms_seconds") o.nms_seconds = numberOption(key, value);
      else if (key == "nms_path_metres") o.nms_path_metres = numberOption(key, value);
      else if (key == "tries_per_revisit") o.tries_per_revisit = countOption(key, value);
      else if (key == "max_loops") o.max_loops = countOption(key, value);
      else if (key == "submap_path_metres") o.submap_path_metres = numberOption(key, value);
      else if (key == "submap_seconds") o.submap_seconds = numberOption(key, value);
      else if (key == "submap_max_scans") o.submap_max_scans = countOption(key, value);
      else if (key == "source_submap") o.source_submap = boolOption(key, value);
      else if (key == "min_overlap") o.min_overlap = numberOption(key, value);
      else if (key == "overlap_distance") o.overlap_distance = numberOption(key, value);
      else if (key == "min_fitness") o.min_fitness = numberOption(key, value);
      else if (key == "max_inlier_rmse") o.max_inlier_rmse = numberOption(key, value);
      else if (key == "drift_fraction") v.drift_fraction = numberOption(key, value);
      else if (key == "drift_deg_per_m") v.drift_deg_per_m = numberOption(key, value);
      else if (key == "max_drift_fraction") v.max_drift_fraction = numberOption(key, value);
      else if (key == "max_drift_deg_per_m") v.max_drift_deg_per_m = numberOption(key, value);
      else if (key == "floor_m") v.floor_m = numberOption(key, value);
      else if (key == "floor_deg") v.floor_deg = numberOption(key, value);
      else if (key == "auto_accept") step.auto_accept = boolOption(key, value);
      else if (key == "deskew") step.deskew = boolOption(key, value);
      else if (key == "accept_min_fitness") step.accept_min_fitness = numberOption(key, value);
      else if (key == "place_recognition") step.place_recognition = boolOption(key, value);
      else if (key == "place_recognition_options") placeRecognitionFromJson(value, step);
      else if (key == "voxel_size") r.voxel_size = numberOption(key, value);
      else if (key == "min_range") r.min_range = numberOption(key, value);
      else if (key == "max_range") r.max_range = numberOption(key, value);
      else if (key == "correspondence_distances") r.icp.correspondence_distances = listOption(key, value);
      else if (key == "ndt_resolutions") r.ndt.resolutions = listOption(key, value);
      else if (key == "threads") r.threads = static_cast<int>(countOption(key, value));
      else if (key == "method") {
        const auto m = value.is_string() ? registration::registrationMethodFromName(value.get<std::string>()) : std::nullopt;
        if (!m) throw std::invalid_argument("loops option method must be \"icp\", \"plane-icp\" or \"ndt\"");
        r.method = *m;
      } else {
        throw std::invalid_argument("unknown loops option '" + key + "'");
      }
    }
  }
  // The NDT fitness gate is the ICP one, so both methods' fitness means the same thing.
  r.ndt.inlier_distance = r.icp.correspondence_distances.back();
  if (const std::string problem = step.validate(); !problem.empty()) throw std::invalid_argument("loops options: " + problem);
  return step;
}

nlohmann::json loopsOptionsToJson(const LoopsStepOptions& step) {
  const auto& o = step.candidates;
  const auto& v = step.consistency;
  const auto& r = o.registration;
  return {
      {"search_radius", o.search_radius},
      {"min_time_separation", o.min_time_separation},
      {"min_sequence_separation", o.min_sequence_separation},
      {"min_path_separation", o.min_path_separation},
      {"max_candidates_per_scan", o.max_candidates_per_scan},
      {"nms_seconds", o.nms_seconds},
      {"nms_path_metres", o.nms_path_metres},
      {"tries_per_revisit", o.tries_per_revisit},
      {"max_loops", o.max_loops},
      {"submap_path_metres", o.submap_path_metres},
      {"submap_seconds", o.submap_seconds},
      {"submap_max_scans", o.submap_max_scans},
      {"source_submap", o.source_submap},
      {"min_overlap", o.min_overlap},
      {"overlap_distance", o.overlap_distance},
      {"min_fitness", o.min_fitness},
      {"max_inlier_rmse", o.max_inlier_rmse},
      {"drift_fraction", v.drift_fraction},
      {"drift_deg_per_m", v.drift_deg_per_m},
      {"max_drift_fraction", v.max_drift_fraction},
      {"max_drift_deg_per_m", v.max_drift_deg_per_m},
      {"floor_m", v.floor_m},
      {"floor_deg", v.floor_deg},
      {"auto_accept", step.auto_accept},
      {"accept_min_fitness", step.accept_min_fitness},
      {"deskew", step.deskew},
      {"place_recognition", step.place_recognition},
      {"place_recognition_options", placeRecognitionToJson(step)},
      {"method", registration::registrationMethodName(r.method)},
      {"voxel_size", r.voxel_size},
      {"min_range", r.min_range},
      {"max_range", r.max_range},
      {"correspondence_distances", r.icp.correspondence_distances},
      {"ndt_resolutions", r.ndt.resolutions},
      {"threads", r.threads},
  };
}

}  // namespace mapstation::pipeline
