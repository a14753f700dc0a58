#include "mapstation/registration/loop_ranking.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace mapstation::registration {

std::vector<TrackPosition> trackPositions(const std::vector<geometry::Pose3>& poses, const std::vector<double>& times) {
  if (poses.size() != times.size()) throw std::invalid_argument("trackPositions: one time per pose");
  std::vector<TrackPosition> out(poses.size());
  double path = 0.0;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    if (i > 0) path += (poses[i].translation() - poses[i - 1].translation()).norm();
    out[i] = {times[i], path};
  }
  return out;
}

bool nearAlongTrack(const TrackPosition& a, const TrackPosition& b, double seconds, double metres) {
  if (std::isfinite(a.time) && std::isfinite(b.time) && std::abs(a.time - b.time) <= seconds) return true;
  return std::abs(a.path - b.path) <= metres;
}

bool sameRevisit(const TrackPair& a, const TrackPair& b, const std::vector<TrackPosition>& track, double seconds,
                 double metres) {
  return nearAlongTrack(track.at(a.earlier), track.at(b.earlier), seconds, metres) &&
         nearAlongTrack(track.at(a.later), track.at(b.later), seconds, metres);
}

std::vector<std::size_t> suppressSameRevisit(const std::vector<TrackPair>& pairs, const std::vector<double>& rank,
                                             const std::vector<TrackPosition>& track, double seconds, double metres,
                                             std::size_t keep_per_revisit) {
  if (pairs.size() != rank.size()) throw std::invalid_argument("suppressSameRevisit: one rank per pair");
  std::vector<std::size_t> order(pairs.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return rank[a] > rank[b]; });
  std::vector<std::size_t> kept;
  for (const std::size_t k : order) {
    std::size_t same = 0;
    for (const std::size_t m : kept) {
      if (sameRevisit(pairs[k], pairs[m], track, seconds, metres) && ++same >= keep_per_revisit) break;
    }
    if (same < keep_per_revisit) kept.push_back(k);
  }
  return kept;
}

}  // namespace mapstation::registration
