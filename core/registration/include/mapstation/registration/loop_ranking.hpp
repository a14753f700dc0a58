#pragma once
// Ranking and thinning of loop-closure candidates along the trajectory: where a scan lies along
// the drive (time and path length), whether two scan pairs are the same revisit of a place
// (both their earlier scans and both their later scans near each other along the trajectory),
// and non-maximum suppression that keeps the best-ranked pairs of each revisit.
#include <cstddef>
#include <vector>

#include "mapstation/geometry/se3.hpp"

namespace mapstation::registration {

// A scan's place along the drive: its time (NaN when unknown) and the path length driven from
// the first scan (metres, the sum of the distances between consecutive poses).
struct TrackPosition {
  double time = 0.0;
  double path = 0.0;
};

std::vector<TrackPosition> trackPositions(const std::vector<geometry::Pose3>& poses, const std::vector<double>& times);

// Two scans are near along the trajectory when they lie within `seconds` of each other (both
// times known) or within `metres` of driven path (a parked robot stays at one place however
// long it waits).
bool nearAlongTrack(const TrackPosition& a, const TrackPosition& b, double seconds, double metres);

// Scan pair by index into the track: earlier < later.
struct TrackPair {
  std::size_t earlier = 0, later = 0;
};

// Same revisit: the earlier scans near each other and the later scans near each other.
bool sameRevisit(const TrackPair& a, const TrackPair& b, const std::vector<TrackPosition>& track, double seconds,
                 double metres);

// Non-maximum suppression: visits the pairs from the highest `rank` down and keeps a pair unless
// `keep_per_revisit` kept pairs already are the same revisit as it. Returns the kept indices into
// `pairs`, best first (ties: the lower index first, so the result is deterministic).
std::vector<std::size_t> suppressSameRevisit(const std::vector<TrackPair>& pairs, const std::vector<double>& rank,
                                             const std::vector<TrackPosition>& track, double seconds, double metres,
                                             std::size_t keep_per_revisit = 1);

}  // namespace mapstation::registration
