#include "loops_verdicts.hpp"

#include <cstdio>
#include <map>

namespace mapstation::pipeline {

std::vector<LoopDecision> decideLoops(const session::Session& snapshot, const std::vector<registration::LoopScan>& scans,
                                      const std::vector<registration::LoopCandidate>& candidates,
                                      const LoopsStepOptions& options) {
  std::vector<geometry::Pose3> poses;
  std::vector<double> times;
  std::map<session::ScanId, std::size_t> index;
  for (std::size_t i = 0; i < scans.size(); ++i) {
    poses.push_back(scans[i].pose);
    times.push_back(scans[i].time);
    index[scans[i].id] = i;
  }
  const auto track = registration::trackPositions(poses, times);

  std::vector<LoopDecision> out(candidates.size());
  std::vector<registration::LoopToCheck> checks;
  std::vector<std::size_t> checked;  // candidate index of each check; accepted loops come after
  for (std::size_t k = 0; k < candidates.size(); ++k) {
    const auto& c = candidates[k];
    if (c.fitness < options.accept_min_fitness) {
      char text[160];
      std::snprintf(text, sizeof text, "fitness %.3f below accept_min_fitness %.3f", c.fitness, options.accept_min_fitness);
      out[k] = {false, "fitness", text};
      continue;
    }
    checks.push_back({c.earlier, c.later, c.T_from_to, c.score});
    checked.push_back(k);
  }
  const std::size_t new_checks = checks.size();
  for (const auto& loop : snapshot.loop_closures) {
    if (loop.status != session::LoopStatus::Accepted) continue;
    const auto a = index.find(loop.from), b = index.find(loop.to);
    if (a == index.end() || b == index.end() || a->second == b->second) continue;
    // Stored as T_from_to; the check wants earlier -> later.
    if (a->second < b->second) {
      checks.push_back({a->second, b->second, loop.measurement, loop.score});
    } else {
      checks.push_back({b->second, a->second, loop.measurement.inverse(), loop.score});
    }
  }
  if (new_checks == 0) return out;
  const auto verdicts = registration::verifyLoopConsistency(checks, poses, track, options.consistency);
  for (std::size_t m = 0; m < new_checks; ++m) {
    const auto& v = verdicts[m];
    out[checked[m]] = {v.consistent, v.kind, v.reason};
  }
  return out;
}

}  // namespace mapstation::pipeline
