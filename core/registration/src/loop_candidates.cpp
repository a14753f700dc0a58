#include "mapstation/registration/loop_candidates.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <set>
#include <stdexcept>

#include "loop_submap.hpp"
#include "mapstation/registration/icp.hpp"
#include "mapstation/registration/loop_ranking.hpp"

namespace mapstation::registration {
namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// A pair to register: from the radius search or given with its own guess.
struct Try {
  TrackPair pair;
  geometry::Pose3 guess = geometry::Pose3::Identity();
  std::string source;
  double offset = 0.0;  // guessed distance between the scans: per later scan the nearest are kept
};

bool farApart(const LoopScan& a, const LoopScan& b, std::size_t ia, std::size_t ib, const LoopCandidateOptions& o) {
  if (std::isfinite(a.time) && std::isfinite(b.time)) return std::abs(b.time - a.time) >= o.min_time_separation;
  return (ib > ia ? ib - ia : ia - ib) >= o.min_sequence_separation;
}

// Drops pairs that have a loop already, or are the same revisit as one; counts why.
class KnownFilter {
 public:
  KnownFilter(const std::vector<LoopScan>& scans, const std::vector<KnownLoop>& known,
              const std::vector<TrackPosition>& track, const LoopCandidateOptions& o, LoopProposalReport& report)
      : scans_(scans), track_(track), options_(o), report_(report) {
    std::map<std::int64_t, std::size_t> index;
    for (std::size_t i = 0; i < scans.size(); ++i) index[scans[i].id] = i;
    for (const KnownLoop& k : known) {
      exact_.insert(std::minmax(k.from, k.to));
      if (!k.rejected) ++active;
      const auto a = index.find(k.from), b = index.find(k.to);
      if (a == index.end() || b == index.end() || a->second == b->second) continue;
      known_.push_back({TrackPair{std::min(a->second, b->second), std::max(a->second, b->second)}, k.rejected});
    }
  }

  bool keep(const TrackPair& p) {
    if (exact_.count(std::minmax(scans_[p.earlier].id, scans_[p.later].id))) {
      ++report_.already_known;
      return false;
    }
    for (const auto& [pair, rejected] : known_) {
      if (!sameRevisit(p, pair, track_, options_.nms_seconds, options_.nms_path_metres)) continue;
      ++report_.near_known;
      if (rejected) ++report_.near_rejected;
      return false;
    }
    return true;
  }

  std::size_t active = 0;  // known loops that count against max_loops

 private:
  const std::vector<LoopScan>& scans_;
  const std::vector<TrackPosition>& track_;
  const LoopCandidateOptions& options_;
  LoopProposalReport& report_;
  std::set<std::pair<std::int64_t, std::int64_t>> exact_;
  std::vector<std::pair<TrackPair, bool>> known_;
};

std::vector<Try> radiusTries(const std::vector<LoopScan>& scans, const std::vector<TrackPosition>& track,
                             const LoopCandidateOptions& o, KnownFilter& filter, LoopProposalReport& report) {
  std::vector<Try> out;
  for (std::size_t j = 0; j < scans.size(); ++j) {
    std::vector<Try> near;
    for (std::size_t i = 0; i < j; ++i) {
      const double d = (scans[j].pose.translation() - scans[i].pose.translation()).norm();
      if (d > o.search_radius || !farApart(scans[i], scans[j], i, j, o)) continue;
      if (track[j].path - track[i].path < o.min_path_separation) continue;
      ++report.pairs_in_radius;
      const TrackPair p{i, j};
      if (!filter.keep(p)) continue;
      near.push_back({p, geometry::relativePose(scans[i].pose, scans[j].pose), "radius", d});
    }
    std::stable_sort(near.begin(), near.end(), [](const Try& a, const Try& b) { return a.offset < b.offset; });
    if (near.size() > o.max_candidates_per_scan) near.resize(o.max_candidates_per_scan);
    out.insert(out.end(), near.begin(), near.end());
  }
  return out;
}

std::vector<TrackPair> pairsOf(const std::vector<Try>& tries) {
  std::vector<TrackPair> out;
  for (const Try& t : tries) out.push_back(t.pair);
  return out;
}

}  // namespace

std::string LoopCandidateOptions::validate() const {
  if (!(search_radius > 0.0) || !std::isfinite(search_radius)) return "search_radius must be positive";
  if (!(min_time_separation >= 0.0)) return "min_time_separation must be 0 or positive";
  if (min_sequence_separation < 1) return "min_sequence_separation must be at least 1";
  if (!(min_path_separation >= 0.0) || !std::isfinite(min_path_separation)) return "min_path_separation must be 0 or positive";
  if (max_candidates_per_scan < 1) return "max_candidates_per_scan must be at least 1";
  if (!(nms_seconds >= 0.0) || !std::isfinite(nms_seconds)) return "nms_seconds must be 0 or positive";
  if (!(nms_path_metres >= 0.0) || !std::isfinite(nms_path_metres)) return "nms_path_metres must be 0 or positive";
  if (tries_per_revisit < 1) return "tries_per_revisit must be at least 1";
  if (!(submap_path_metres >= 0.0) || !std::isfinite(submap_path_metres)) return "submap_path_metres must be 0 or positive";
  if (!(submap_seconds >= 0.0) || !std::isfinite(submap_seconds)) return "submap_seconds must be 0 or positive";
  if (submap_max_scans < 1) return "submap_max_scans must be at least 1";
  if (!(min_overlap >= 0.0 && min_overlap <= 1.0)) return "min_overlap must lie in [0, 1]";
  if (!(overlap_distance > 0.0)) return "overlap_distance must be positive";
  if (!(min_fitness >= 0.0 && min_fitness <= 1.0)) return "min_fitness must lie in [0, 1]";
  if (!(max_inlier_rmse > 0.0)) return "max_inlier_rmse must be positive";
  return registration.validate();
}

std::vector<LoopCandidate> proposeLoopCandidates(const std::vector<LoopScan>& scans, const LoopCloudLoader& load_points,
                                                 const std::vector<KnownLoop>& known, const LoopCandidateOptions& options,
                                                 LoopProposalReport* report_out,
                                                 common::Progress* progress,
                                                 const std::vector<GuessedPair>& guessed) {
  if (std::string problem = options.validate(); !problem.empty()) throw std::invalid_argument("loops options: " + problem);
  for (const GuessedPair& g : guessed) {
    if (g.earlier >= g.later || g.later >= scans.size()) {
      throw std::invalid_argument("guessed loop pair (" + std::to_string(g.earlier) + ", " + std::to_string(g.later) +
                                  "): indices must satisfy earlier < later < " + std::to_string(scans.size()));
    }
  }
  LoopProposalReport report;
  std::vector<geometry::Pose3> poses;
  std::vector<double> times;
  for (const LoopScan& s : scans) {
    poses.push_back(s.pose);
    times.push_back(s.time);
  }
  const std::vector<TrackPosition> track = trackPositions(poses, times);
  KnownFilter filter(scans, known, track, options, report);

  // 1. Pairs from the current poses alone (cheap) and the guessed ones, known revisits dropped.
  std::vector<Try> tries = radiusTries(scans, track, options, filter, report);
  report.guessed_pairs = guessed.size();
  for (const GuessedPair& g : guessed) {
    const TrackPair p{g.earlier, g.later};
    if (filter.keep(p)) tries.push_back({p, g.T_from_to_guess, g.source.empty() ? "guessed" : g.source, g.T_from_to_guess.translation().norm()});
  }
  // 2. Overlap at the guess (cheap next to registering): too little and the pair is dropped; it
  // also ranks the tries, since the nearest pair is not the one that sees the most in common
  // when the sensor's field of view is narrow and the place is revisited from another direction.
  detail::LoopClouds clouds(load_points, options.registration,
                            {options.submap_path_metres, options.submap_seconds, options.submap_max_scans}, poses, track);
  // The later end as a submap too (same neighbours, in its frame) when source_submap is on.
  const auto sourceOf = [&](std::size_t i) -> const std::vector<Eigen::Vector3d>& {
    return options.source_submap ? clouds.submapPoints(i) : clouds.source(i);
  };
  std::vector<Try> seen;
  std::vector<double> overlaps;
  for (std::size_t k = 0; k < tries.size(); ++k) {
    common::throwIfCancelled(progress);
    common::report(progress, 0.5 * static_cast<double>(k) / static_cast<double>(tries.size()), "registering loop candidates");
    clouds.trim();
    const Try& t = tries[k];
    RegistrationResult overlap;
    evaluateFitness(sourceOf(t.pair.later), clouds.tree(t.pair.earlier), t.guess, options.overlap_distance,
                    options.registration.threads, overlap);
    if (overlap.fitness < options.min_overlap) {
      ++report.low_overlap;
      continue;
    }
    seen.push_back(t);
    overlaps.push_back(overlap.fitness);
  }
  // 3. A few tries per revisit, the largest overlap first.
  const std::vector<std::size_t> order = suppressSameRevisit(pairsOf(seen), overlaps, track, options.nms_seconds,
                                                             options.nms_path_metres, options.tries_per_revisit);
  report.suppressed = seen.size() - order.size();

  // 4. Registration against the earlier scan's submap, gate.
  std::vector<LoopCandidate> passed;
  for (std::size_t k = 0; k < order.size(); ++k) {
    common::throwIfCancelled(progress);
    common::report(progress, 0.5 + 0.5 * static_cast<double>(k) / static_cast<double>(order.size()), "registering loop candidates");
    clouds.trim();
    const Try& t = seen[order[k]];
    const std::size_t from = t.pair.earlier, to = t.pair.later;
    // The later scan (source) onto the earlier one's submap (target): T_target_source = T_from_to.
    const auto& source = sourceOf(to);
    const auto start = Clock::now();
    const RegistrationResult r = registerPreprocessed(source, clouds.target(from), t.guess, options.registration);
    report.registration_seconds += secondsSince(start);
    ++report.registered;
    if (!r.usable()) {
      ++report.registration_failed;
      continue;
    }
    if (r.fitness < options.min_fitness || r.inlier_rmse > options.max_inlier_rmse) {
      ++report.below_gate;
      continue;
    }
    LoopCandidate c;
    c.from = scans[from].id;
    c.to = scans[to].id;
    c.earlier = from;
    c.later = to;
    c.T_from_to = r.T_target_source;
    c.information = r.information;
    c.fitness = r.fitness;
    c.inlier_rmse = r.inlier_rmse;
    c.score = std::clamp(r.fitness * (1.0 - 0.5 * r.inlier_rmse / options.max_inlier_rmse), 0.0, 1.0);
    c.overlap = overlaps[order[k]];
    const geometry::Pose3 correction = geometry::relativePose(t.guess, r.T_target_source);
    c.correction_m = correction.translation().norm();
    c.correction_deg = Eigen::AngleAxisd(correction.linear()).angle() * 180.0 / M_PI;
    c.submap_scans = clouds.members(from);
    c.method = r.method;
    c.source = t.source;
    passed.push_back(c);
  }
  report.loading_seconds = clouds.loading_seconds;
  report.submap_seconds = clouds.submap_seconds;

  // 5. The best-scored pair of each revisit, then the best up to the session's cap.
  std::vector<TrackPair> passed_pairs;
  std::vector<double> scores;
  for (const LoopCandidate& c : passed) {
    passed_pairs.push_back({c.earlier, c.later});
    scores.push_back(c.score);
  }
  std::vector<std::size_t> best = suppressSameRevisit(passed_pairs, scores, track, options.nms_seconds, options.nms_path_metres, 1);
  report.same_revisit = passed.size() - best.size();
  const std::size_t room = options.max_loops > filter.active ? options.max_loops - filter.active : 0;
  if (best.size() > room) {
    report.over_cap = best.size() - room;
    best.resize(room);
  }
  std::vector<LoopCandidate> out;
  for (const std::size_t k : best) out.push_back(passed[k]);
  std::sort(out.begin(), out.end(), [](const LoopCandidate& a, const LoopCandidate& b) {
    return a.later < b.later || (a.later == b.later && a.earlier < b.earlier);
  });
  report.proposed = out.size();
  common::throwIfCancelled(progress);
  common::report(progress, 1.0, "registering loop candidates");
  if (report_out) *report_out = report;
  return out;
}

}  // namespace mapstation::registration
