// Place recognition: describe every (levelled, optionally accumulated) scan, query the earlier
// ones by ring key, confirm with the column-shift comparison, and build the yaw guess.
#include "mapstation/registration/place_recognition.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <stdexcept>

#include "bev_overlap.hpp"
#include "mapstation/registration/register_clouds.hpp"

namespace mapstation::registration {
namespace {

using Clock = std::chrono::steady_clock;
double secondsSince(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

bool farEnoughApart(const std::vector<LoopScan>& scans, std::size_t a, std::size_t b,
                    const PlaceRecognitionOptions& o) {
  const double ta = scans[a].time, tb = scans[b].time;
  if (std::isfinite(ta) && std::isfinite(tb)) return std::abs(tb - ta) >= o.min_time_separation;
  return (a > b ? a - b : b - a) >= o.min_sequence_separation;
}

// A previous scan kept for accumulation: its points (own frame) and pose.
struct Recent {
  std::vector<Eigen::Vector3d> points;
  geometry::Pose3 pose;
};

// The cloud to describe for scan i: its own points plus the recent scans moved into its frame by
// the relative poses (only relative motion, so drift in the world frame does not matter), levelled.
std::vector<Eigen::Vector3d> describedCloud(const std::vector<Eigen::Vector3d>& own, const geometry::Pose3& pose,
                                            const std::deque<Recent>& recent, const PlaceRecognitionOptions& o) {
  const Eigen::Matrix3d L = o.level_with_pose ? levellingRotation(pose.linear()) : Eigen::Matrix3d::Identity();
  std::vector<Eigen::Vector3d> cloud;
  cloud.reserve(own.size());
  for (const auto& p : own) cloud.push_back(L * p);
  double path = 0.0;
  Eigen::Vector3d next_position = pose.translation();
  for (auto it = recent.rbegin(); it != recent.rend(); ++it) {  // newest first
    path += (it->pose.translation() - next_position).norm();
    next_position = it->pose.translation();
    if (path > o.accumulate_distance) break;
    const geometry::Pose3 T = pose.inverse() * it->pose;  // T_current_previous
    const Eigen::Matrix3d R = L * T.linear();
    const Eigen::Vector3d t = L * T.translation();
    for (const auto& p : it->points) cloud.push_back(R * p + t);
  }
  return cloud;
}

}  // namespace

RegistrationOptions defaultVerificationRegistration() {
  RegistrationOptions o;
  o.method = RegistrationMethod::PlaneIcp;
  o.voxel_size = 0.3;
  o.icp.correspondence_distances = {2.0, 1.0, 0.5};
  o.threads = 1;
  return o;
}

std::string PlaceRecognitionOptions::validate() const {
  if (std::string e = descriptor.validate(); !e.empty()) return "descriptor." + e;
  if (!(min_time_separation >= 0.0) || !std::isfinite(min_time_separation)) return "min_time_separation must be >= 0";
  if (min_sequence_separation < 1) return "min_sequence_separation must be >= 1";
  if (ring_key_candidates < 1) return "ring_key_candidates must be >= 1";
  if (!(max_distance > 0.0 && max_distance <= 1.0)) return "max_distance must be in (0, 1]";
  if (max_matches_per_scan < 1) return "max_matches_per_scan must be >= 1";
  if (accumulate_scans > 1000) return "accumulate_scans must be <= 1000";
  if (!(accumulate_distance >= 0.0) || !std::isfinite(accumulate_distance)) return "accumulate_distance must be >= 0";
  if (!(overlap_cell > 0.0) || !std::isfinite(overlap_cell)) return "overlap_cell must be positive";
  if (!(overlap_search_radius >= 0.0) || !(overlap_search_radius <= 1000.0 * overlap_cell)) {
    return "overlap_search_radius must be in [0, 1000 overlap_cell]";
  }
  if (!(min_overlap >= 0.0 && min_overlap <= 1.0)) return "min_overlap must be in [0, 1]";
  if (!(structure_min_height >= 0.0) || !std::isfinite(structure_min_height)) return "structure_min_height must be >= 0";
  if (verify_registration) {
    if (std::string e = registration.validate(); !e.empty()) return "registration." + e;
    if (!(min_fitness >= 0.0 && min_fitness <= 1.0)) return "min_fitness must be in [0, 1]";
    if (!(max_inlier_rmse > 0.0)) return "max_inlier_rmse must be positive";
    if (max_registrations_per_scan < 1) return "max_registrations_per_scan must be >= 1";
  }
  return "";
}

std::string PlaceRecognitionReport::summary() const {
  char line[320];
  std::snprintf(line, sizeof line,
                "%zu scans (%zu empty), %zu comparisons, %zu low overlap, %zu registrations (%zu below fitness), "
                "%zu matches; load %.2f s, describe %.2f s, query %.2f s (verify %.2f s)",
                scans, empty_descriptors, comparisons, low_overlap, registrations, below_fitness, matches,
                loading_seconds, describe_seconds, query_seconds, verify_seconds);
  return line;
}

Eigen::Matrix3d levellingRotation(const Eigen::Matrix3d& R_world_scan) {
  // Heading of the scan's x axis in the world's xy plane (an x axis pointing straight up or down
  // has none: the heading is then taken as 0, which only changes the yaw origin).
  const double heading = std::atan2(R_world_scan(1, 0), R_world_scan(0, 0));
  return Eigen::AngleAxisd(-heading, Eigen::Vector3d::UnitZ()).toRotationMatrix() * R_world_scan;
}

std::vector<PlaceMatch> recognizePlaces(const std::vector<LoopScan>& scans,
                                        const std::function<std::vector<Eigen::Vector3d>(std::size_t)>& load_points,
                                        const PlaceRecognitionOptions& options, PlaceRecognitionReport* report,
                                        common::Progress* progress) {
  if (const std::string error = options.validate(); !error.empty()) {
    throw std::invalid_argument("PlaceRecognitionOptions: " + error);
  }
  PlaceRecognitionReport local;
  PlaceRecognitionReport& rep = report ? *report : local;
  rep = PlaceRecognitionReport{};
  rep.scans = scans.size();

  std::vector<ScanContext> descriptors;
  descriptors.reserve(scans.size());
  std::vector<Eigen::Matrix3d> levelling;
  levelling.reserve(scans.size());
  std::vector<std::vector<Eigen::Vector2f>> cells(scans.size());  // structure cells, verify_overlap only
  std::vector<std::vector<Eigen::Vector3d>> prepared(scans.size());  // downsampled, verify_registration only
  const ScanContextOptions& d = options.descriptor;
  std::deque<Recent> recent;
  std::vector<PlaceMatch> matches;

  for (std::size_t i = 0; i < scans.size(); ++i) {
    auto t0 = Clock::now();
    std::vector<Eigen::Vector3d> own = load_points(i);
    rep.loading_seconds += secondsSince(t0);

    t0 = Clock::now();
    const std::vector<Eigen::Vector3d> cloud = describedCloud(own, scans[i].pose, recent, options);
    descriptors.push_back(makeScanContext(cloud, d));
    if (options.verify_overlap) {
      cells[i] = detail::structureCells(cloud, descriptors.back().floor_z, options.structure_min_height, d.max_height,
                                        d.max_radius, options.overlap_cell);
    }
    if (options.verify_registration) prepared[i] = preprocessForRegistration(own, options.registration);
    levelling.push_back(options.level_with_pose ? levellingRotation(scans[i].pose.linear())
                                                : Eigen::Matrix3d::Identity());
    if (options.accumulate_scans > 0) {
      recent.push_back({std::move(own), scans[i].pose});
      if (recent.size() > options.accumulate_scans) recent.pop_front();
    }
    rep.describe_seconds += secondsSince(t0);
    const ScanContext& current = descriptors.back();
    if (current.empty()) ++rep.empty_descriptors;

    // Query: the earlier scans with the nearest ring keys, then the full comparison.
    t0 = Clock::now();
    if (!current.empty()) {
      std::vector<std::pair<double, std::size_t>> ranked;
      for (std::size_t j = 0; j < i; ++j) {
        if (descriptors[j].empty() || !farEnoughApart(scans, j, i, options)) continue;
        ranked.emplace_back(ringKeyDistance(descriptors[j], current), j);
      }
      const std::size_t k = std::min(options.ring_key_candidates, ranked.size());
      std::partial_sort(ranked.begin(), ranked.begin() + static_cast<std::ptrdiff_t>(k), ranked.end());
      std::vector<PlaceMatch> found;
      for (std::size_t c = 0; c < k; ++c) {
        const std::size_t j = ranked[c].second;
        const ScanContextMatch m = compareScanContexts(descriptors[j], current, d);
        ++rep.comparisons;
        if (!m.valid() || m.distance > options.max_distance) continue;
        detail::BevAlignment bev;
        if (options.verify_overlap) {
          const auto t1 = Clock::now();
          bev = detail::alignCells(cells[j], cells[i], m.yaw, options.overlap_cell, options.overlap_search_radius);
          rep.verify_seconds += secondsSince(t1);
          if (bev.overlap < options.min_overlap) {
            ++rep.low_overlap;
            continue;
          }
        }
        PlaceMatch pm;
        pm.earlier = j;
        pm.later = i;
        pm.earlier_id = scans[j].id;
        pm.later_id = scans[i].id;
        pm.distance = m.distance;
        pm.yaw = m.yaw;
        pm.overlap = bev.overlap;
        pm.common_columns = m.common_columns;
        // T_earlier_later = T_earlier_levelled * [Rz(yaw), (t, 0)] * T_levelled_later, the levelling
        // transforms being pure rotations.
        geometry::Pose3 levelled = geometry::Pose3::Identity();
        levelled.linear() = Eigen::AngleAxisd(m.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
        levelled.translation() << bev.translation, 0.0;
        pm.T_from_to_guess.linear() = levelling[j].transpose() * levelled.linear() * levelling[i];
        pm.T_from_to_guess.translation() = levelling[j].transpose() * levelled.translation();
        found.push_back(pm);
      }
      std::sort(found.begin(), found.end(), [](const PlaceMatch& a, const PlaceMatch& b) {
        return a.distance != b.distance ? a.distance < b.distance : a.earlier < b.earlier;
      });
      if (options.verify_registration) {
        // Register the later scan onto the earlier from the guess, best candidates first.
        const auto t1 = Clock::now();
        std::vector<PlaceMatch> verified;
        for (std::size_t c = 0; c < found.size() && c < options.max_registrations_per_scan &&
                                verified.size() < options.max_matches_per_scan;
             ++c) {
          PlaceMatch& pm = found[c];
          const RegistrationResult r =
              registerPreprocessed(prepared[i], prepared[pm.earlier], pm.T_from_to_guess, options.registration);
          ++rep.registrations;
          if (!r.converged() || r.fitness < options.min_fitness || r.inlier_rmse > options.max_inlier_rmse) {
            ++rep.below_fitness;
            continue;
          }
          pm.fitness = r.fitness;
          pm.T_from_to_guess = r.T_target_source;
          verified.push_back(pm);
        }
        found = std::move(verified);
        rep.verify_seconds += secondsSince(t1);
      }
      if (found.size() > options.max_matches_per_scan) found.resize(options.max_matches_per_scan);
      matches.insert(matches.end(), found.begin(), found.end());
    }
    rep.query_seconds += secondsSince(t0);
    common::throwIfCancelled(progress);
    common::report(progress, static_cast<double>(i + 1) / static_cast<double>(scans.size()), "recognizing places");
  }
  rep.matches = matches.size();
  return matches;
}

}  // namespace mapstation::registration
