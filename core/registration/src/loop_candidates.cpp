#include "mapstation/registration/loop_candidates.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <stdexcept>

#include "mapstation/registration/icp.hpp"
#include "mapstation/registration/kdtree.hpp"

namespace mapstation::registration {
namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

struct Pair {
  std::size_t earlier = 0, later = 0;
  double distance = 0.0;
};

// Each scan is read and preprocessed once, however many pairs it is part of.
class CloudCache {
 public:
  CloudCache(const std::function<std::vector<Eigen::Vector3d>(std::size_t)>& load, const RegistrationOptions& options,
             LoopProposalReport& report)
      : load_(load), options_(options), report_(report) {}

  // As a source (voxel_size) and as a target (finer for NDT); both from one read.
  const std::vector<Eigen::Vector3d>& source(std::size_t i) { return entry(i).source; }
  const std::vector<Eigen::Vector3d>& target(std::size_t i) { return entry(i).target; }
  const KdTree& tree(std::size_t i) {
    auto it = trees_.find(i);
    if (it != trees_.end()) return it->second;
    return trees_.emplace(i, KdTree(entry(i).source)).first->second;
  }

 private:
  const std::function<std::vector<Eigen::Vector3d>(std::size_t)>& load_;
  const RegistrationOptions& options_;
  LoopProposalReport& report_;
  struct Entry {
    std::vector<Eigen::Vector3d> source, target;
  };
  const Entry& entry(std::size_t i) {
    auto it = entries_.find(i);
    if (it != entries_.end()) return it->second;
    const auto start = Clock::now();
    const std::vector<Eigen::Vector3d> raw = load_(i);
    Entry e;
    e.source = preprocessForRegistration(raw, options_);
    e.target = options_.method == RegistrationMethod::Ndt ? preprocessTargetForRegistration(raw, options_) : e.source;
    report_.loading_seconds += secondsSince(start);
    return entries_.emplace(i, std::move(e)).first->second;
  }
  std::map<std::size_t, Entry> entries_;
  std::map<std::size_t, KdTree> trees_;
};

bool farApart(const LoopScan& a, const LoopScan& b, std::size_t ia, std::size_t ib, const LoopCandidateOptions& o) {
  if (std::isfinite(a.time) && std::isfinite(b.time)) return std::abs(b.time - a.time) >= o.min_time_separation;
  return (ib > ia ? ib - ia : ia - ib) >= o.min_sequence_separation;
}

}  // namespace

std::string LoopCandidateOptions::validate() const {
  if (!(search_radius > 0.0) || !std::isfinite(search_radius)) return "search_radius must be positive";
  if (!(min_time_separation >= 0.0)) return "min_time_separation must be 0 or positive";
  if (min_sequence_separation < 1) return "min_sequence_separation must be at least 1";
  if (max_candidates_per_scan < 1) return "max_candidates_per_scan must be at least 1";
  if (!(min_overlap >= 0.0 && min_overlap <= 1.0)) return "min_overlap must lie in [0, 1]";
  if (!(overlap_distance > 0.0)) return "overlap_distance must be positive";
  if (!(min_fitness >= 0.0 && min_fitness <= 1.0)) return "min_fitness must lie in [0, 1]";
  if (!(max_inlier_rmse > 0.0)) return "max_inlier_rmse must be positive";
  return registration.validate();
}

std::vector<LoopCandidate> proposeLoopCandidates(
    const std::vector<LoopScan>& scans, const std::function<std::vector<Eigen::Vector3d>(std::size_t)>& load_points,
    const std::set<std::pair<std::int64_t, std::int64_t>>& known_pairs, const LoopCandidateOptions& options,
    LoopProposalReport* report_out, const std::function<void(double)>& progress) {
  if (std::string problem = options.validate(); !problem.empty()) throw std::invalid_argument("loops options: " + problem);
  LoopProposalReport report;

  // Candidate pairs from the current poses alone (cheap), nearest first per later scan.
  std::vector<Pair> pairs;
  for (std::size_t j = 0; j < scans.size(); ++j) {
    std::vector<Pair> near;
    for (std::size_t i = 0; i < j; ++i) {
      const double d = (scans[j].pose.translation() - scans[i].pose.translation()).norm();
      if (d > options.search_radius || !farApart(scans[i], scans[j], i, j, options)) continue;
      ++report.pairs_in_radius;
      const auto key = std::minmax(scans[i].id, scans[j].id);
      if (known_pairs.count({key.first, key.second})) {
        ++report.already_known;
        continue;
      }
      near.push_back({i, j, d});
    }
    std::sort(near.begin(), near.end(), [](const Pair& a, const Pair& b) {
      return a.distance < b.distance || (a.distance == b.distance && a.earlier < b.earlier);
    });
    if (near.size() > options.max_candidates_per_scan) near.resize(options.max_candidates_per_scan);
    pairs.insert(pairs.end(), near.begin(), near.end());
  }

  CloudCache cache(load_points, options.registration, report);
  std::vector<LoopCandidate> out;
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    if (progress) progress(static_cast<double>(k) / static_cast<double>(pairs.size()));
    const Pair& pr = pairs[k];
    const LoopScan& from = scans[pr.earlier];
    const LoopScan& to = scans[pr.later];
    // Register the later scan (source) onto the earlier one (target): T_target_source = T_from_to.
    const geometry::Pose3 guess = geometry::relativePose(from.pose, to.pose);
    const auto& target = cache.target(pr.earlier);
    const auto& source = cache.source(pr.later);
    RegistrationResult overlap;
    evaluateFitness(source, cache.tree(pr.earlier), guess, options.overlap_distance, options.registration.threads, overlap);
    if (overlap.fitness < options.min_overlap) {
      ++report.low_overlap;
      continue;
    }
    const auto start = Clock::now();
    const RegistrationResult r = registerPreprocessed(source, target, guess, options.registration);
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
    c.from = from.id;
    c.to = to.id;
    c.T_from_to = r.T_target_source;
    c.information = r.information;
    c.fitness = r.fitness;
    c.inlier_rmse = r.inlier_rmse;
    c.overlap = overlap.fitness;
    const geometry::Pose3 correction = geometry::relativePose(guess, r.T_target_source);
    c.correction_m = correction.translation().norm();
    c.correction_deg = Eigen::AngleAxisd(correction.linear()).angle() * 180.0 / M_PI;
    c.method = r.method;
    out.push_back(c);
  }
  report.proposed = out.size();
  if (progress) progress(1.0);
  if (report_out) *report_out = report;
  return out;
}

}  // namespace mapstation::registration
