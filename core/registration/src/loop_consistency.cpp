#include "mapstation/registration/loop_consistency.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <stdexcept>

namespace mapstation::registration {
namespace {

using geometry::Pose3;

Pose3 odometry(const std::vector<Pose3>& poses, std::size_t from, std::size_t to) {
  return geometry::relativePose(poses.at(from), poses.at(to));
}

CycleCheck measure(const Pose3& cycle, double path, const LoopConsistencyOptions& o) {
  CycleCheck c;
  c.error_m = cycle.translation().norm();
  c.error_deg = Eigen::AngleAxisd(cycle.linear()).angle() * 180.0 / M_PI;
  c.bound_m = o.drift_fraction * path + o.floor_m;
  c.bound_deg = o.drift_deg_per_m * path + o.floor_deg;
  return c;
}

std::string format(const char* pattern, double a, double b, double c, double d) {
  char text[200];
  std::snprintf(text, sizeof text, pattern, a, b, c, d);
  return text;
}

// The largest clique of `adjacent`, greedily grown from every seed (most connected candidates
// first); among cliques of one size the one with the higher score sum. Exact on small graphs of
// the shapes we see (a few consistent groups); a heuristic in general, which PCM allows.
std::vector<std::size_t> largestClique(const std::vector<std::vector<bool>>& adjacent, const std::vector<double>& score) {
  const std::size_t n = adjacent.size();
  std::vector<std::size_t> degree(n, 0);
  for (std::size_t i = 0; i < n; ++i) degree[i] = static_cast<std::size_t>(std::count(adjacent[i].begin(), adjacent[i].end(), true));
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return degree[a] > degree[b] || (degree[a] == degree[b] && score[a] > score[b]);
  });
  std::vector<std::size_t> best;
  double best_score = -1.0;
  for (const std::size_t seed : order) {
    if (degree[seed] + 1 < best.size()) continue;  // cannot beat the best any more
    std::vector<std::size_t> clique{seed};
    for (const std::size_t k : order) {
      if (k == seed || !adjacent[seed][k]) continue;
      if (std::all_of(clique.begin(), clique.end(), [&](std::size_t m) { return adjacent[k][m]; })) clique.push_back(k);
    }
    double sum = 0.0;
    for (const std::size_t k : clique) sum += score[k];
    if (clique.size() > best.size() || (clique.size() == best.size() && sum > best_score)) {
      best = clique;
      best_score = sum;
    }
  }
  return best;
}

}  // namespace

std::string LoopConsistencyOptions::validate() const {
  if (!(drift_fraction >= 0.0) || !std::isfinite(drift_fraction)) return "drift_fraction must be 0 or positive";
  if (!(drift_deg_per_m >= 0.0) || !std::isfinite(drift_deg_per_m)) return "drift_deg_per_m must be 0 or positive";
  if (!(max_drift_fraction >= drift_fraction) || !std::isfinite(max_drift_fraction)) {
    return "max_drift_fraction must be at least drift_fraction";
  }
  if (!(max_drift_deg_per_m >= drift_deg_per_m) || !std::isfinite(max_drift_deg_per_m)) {
    return "max_drift_deg_per_m must be at least drift_deg_per_m";
  }
  if (!(floor_m > 0.0) || !std::isfinite(floor_m)) return "floor_m must be positive";
  if (!(floor_deg > 0.0) || !std::isfinite(floor_deg)) return "floor_deg must be positive";
  return "";
}

CycleCheck checkLoopPair(const LoopToCheck& a, const LoopToCheck& b, const std::vector<Pose3>& poses,
                         const std::vector<TrackPosition>& track, const LoopConsistencyOptions& options) {
  // T_ia_ja * T_ja_jb * T_jb_ib * T_ib_ia: identity when both loops and the odometry agree.
  const Pose3 cycle = a.T_from_to * odometry(poses, a.later, b.later) * b.T_from_to.inverse() *
                      odometry(poses, b.earlier, a.earlier);
  const double path = std::abs(track.at(a.later).path - track.at(b.later).path) +
                      std::abs(track.at(b.earlier).path - track.at(a.earlier).path);
  return measure(cycle, path, options);
}

CycleCheck checkLoopAgainstOdometry(const LoopToCheck& loop, const std::vector<Pose3>& poses,
                                    const std::vector<TrackPosition>& track, const LoopConsistencyOptions& options) {
  const Pose3 cycle = loop.T_from_to * odometry(poses, loop.later, loop.earlier);
  return measure(cycle, std::abs(track.at(loop.later).path - track.at(loop.earlier).path), options);
}

std::vector<LoopVerdict> verifyLoopConsistency(const std::vector<LoopToCheck>& loops, const std::vector<Pose3>& poses,
                                               const std::vector<TrackPosition>& track,
                                               const LoopConsistencyOptions& options) {
  if (const std::string problem = options.validate(); !problem.empty()) {
    throw std::invalid_argument("loop consistency options: " + problem);
  }
  if (poses.size() != track.size()) throw std::invalid_argument("verifyLoopConsistency: one track position per pose");
  for (const auto& l : loops) {
    if (l.earlier >= poses.size() || l.later >= poses.size()) throw std::invalid_argument("verifyLoopConsistency: scan index out of range");
  }
  std::vector<LoopVerdict> out(loops.size());
  const std::size_t n = loops.size();
  // The plausibility check of every loop against the odometry (see max_drift_fraction).
  LoopConsistencyOptions loose = options;
  loose.drift_fraction = options.max_drift_fraction;
  loose.drift_deg_per_m = options.max_drift_deg_per_m;
  std::vector<CycleCheck> plausibility(n);
  std::size_t plausible = 0, only = 0;
  for (std::size_t a = 0; a < n; ++a) {
    plausibility[a] = checkLoopAgainstOdometry(loops[a], poses, track, loose);
    if (plausibility[a].consistent()) {
      ++plausible;
      only = a;
    }
  }
  if (plausible <= 1) {
    // One loop, or one plausible loop among look-alikes: only the odometry can judge it, at the
    // strict bound.
    for (std::size_t a = 0; a < n; ++a) {
      const bool judged = plausible == 1 && a == only;
      const CycleCheck c = judged || n == 1 ? checkLoopAgainstOdometry(loops[a], poses, track, options) : plausibility[a];
      out[a].consistent = (judged || n == 1) && c.consistent();
      out[a].kind = out[a].consistent ? "odometry" : "odometry-disagrees";
      const char* pattern = out[a].consistent
                                ? "the only plausible loop: agrees with the odometry (%.2f m, %.2f deg; bound %.2f m, %.2f deg)"
                            : judged || n == 1
                                ? "the only plausible loop: disagrees with the odometry (%.2f m, %.2f deg; bound %.2f m, %.2f deg)"
                                : "implausible against the odometry (%.2f m, %.2f deg off; the most it can have drifted there: "
                                  "%.2f m, %.2f deg)";
      out[a].reason = format(pattern, c.error_m, c.error_deg, c.bound_m, c.bound_deg);
    }
    return out;
  }
  std::vector<std::vector<bool>> adjacent(n, std::vector<bool>(n, false));
  std::vector<double> score(n);
  for (std::size_t a = 0; a < n; ++a) {
    score[a] = loops[a].score;
    if (!plausibility[a].consistent()) continue;
    for (std::size_t b = a + 1; b < n; ++b) {
      if (!plausibility[b].consistent()) continue;
      adjacent[a][b] = adjacent[b][a] = checkLoopPair(loops[a], loops[b], poses, track, options).consistent();
    }
  }
  const std::vector<std::size_t> clique = largestClique(adjacent, score);
  std::vector<bool> in_clique(n, false);
  if (clique.size() >= 2) {
    for (const std::size_t k : clique) in_clique[k] = true;
  }
  for (std::size_t a = 0; a < n; ++a) {
    std::size_t agree = 0;
    for (std::size_t b = 0; b < n; ++b) agree += adjacent[a][b] ? 1 : 0;
    LoopVerdict& v = out[a];
    if (!plausibility[a].consistent()) {
      const CycleCheck& c = plausibility[a];
      v.kind = "odometry-disagrees";
      v.reason = format("implausible against the odometry (%.2f m, %.2f deg off; the most it can have drifted there: "
                        "%.2f m, %.2f deg)",
                        c.error_m, c.error_deg, c.bound_m, c.bound_deg);
    } else if (in_clique[a]) {
      v.consistent = true;
      v.partners = clique.size() - 1;
      v.kind = "consistent";
      v.reason = "consistent with " + std::to_string(v.partners) + " other loops";
    } else if (clique.size() < 2) {
      v.kind = "no-partner";
      v.reason = "no other loop agrees with it (" + std::to_string(n) + " loops, none pairwise consistent)";
    } else {
      v.kind = "inconsistent";
      v.reason = "inconsistent with the largest consistent set (" + std::to_string(clique.size()) + " loops; agrees with " +
                 std::to_string(agree) + " loops)";
    }
  }
  return out;
}

}  // namespace mapstation::registration
