#pragma once
// Pairwise consistency of loop closures with each other and with the odometry, after PCM
// (Mangelson, Dominic, Eustice, Vasudevan: "Pairwise Consistent Measurement Set Maximization for
// Robust Multi-robot Map Merging", ICRA 2018). Loops a (i_a -> j_a) and b (i_b -> j_b) are
// consistent when the cycle
//     E = Z_a * O(j_a -> j_b) * Z_b^-1 * O(i_b -> i_a)
// (Z: a loop's measurement T_from_to; O(x -> y) = T_world_x^-1 T_world_y from the current poses)
// is close to the identity relative to what the odometry can have drifted on the two stretches
// it crosses: |t(E)| <= drift_fraction * L + floor_m and angle(E) <= drift_deg_per_m * L +
// floor_deg, with L = |s(j_a) - s(j_b)| + |s(i_b) - s(i_a)| the driven path of those stretches.
// The loops kept are the largest set of pairwise consistent ones (a maximum clique of the
// consistency graph, found greedily from every seed).
//
// A single loop can only be checked against the odometry it closes (the cycle Z * O(j -> i),
// L = |s(j) - s(i)|), which is weak: a long loop allows a large error. That check is used only
// when there is no other loop at all (no other candidate and no accepted loop). With several
// loops of which none agrees with another, odometry cannot tell which is right: none is verified.
// Every loop must also be plausible against the odometry under a looser bound (max_drift_*): in
// a symmetric building two look-alike matches turned by 180 degrees agree with each other (the
// symmetry is global) while each claims the odometry drifted tens of metres over a short path.
// A loop that is the only plausible one is judged like a lone loop, by the odometry alone.
#include <cstddef>
#include <string>
#include <vector>

#include "mapstation/geometry/se3.hpp"
#include "mapstation/registration/loop_ranking.hpp"

namespace mapstation::registration {

struct LoopConsistencyOptions {
  // Odometry drift allowed per metre of driven path (translation, a fraction of the path). LiDAR
  // odometry drifts well under 1 %; 2 % leaves room for the loops' own registration error.
  double drift_fraction = 0.02;
  // Rotation drift allowed per metre of path (degrees per metre).
  double drift_deg_per_m = 0.05;
  // Allowed on any cycle however short: two registrations' errors (metres, degrees).
  double floor_m = 0.3;
  double floor_deg = 1.5;
  // The plausibility bound every loop is held to against the odometry alone, whatever the other
  // loops say: the most the odometry can have drifted per metre of path between the loop's ends
  // (5 % and 0.2 deg/m, plus the floors). Looser than the pairwise bound, which compares loops
  // with each other; a loop beyond it would need a drift no LiDAR odometry has.
  double max_drift_fraction = 0.05;
  double max_drift_deg_per_m = 0.2;
  std::string validate() const;  // "" when valid, else names the field
};

struct LoopToCheck {
  std::size_t earlier = 0, later = 0;  // indices into the poses / track
  geometry::Pose3 T_from_to = geometry::Pose3::Identity();
  double score = 0.0;  // breaks ties between cliques of one size (the higher sum wins)
};

// Error of a cycle and the bound it is held to.
struct CycleCheck {
  double error_m = 0.0, error_deg = 0.0;
  double bound_m = 0.0, bound_deg = 0.0;
  bool consistent() const { return error_m <= bound_m && error_deg <= bound_deg; }
};

// The cycle of two loops, and of one loop with the odometry alone.
CycleCheck checkLoopPair(const LoopToCheck& a, const LoopToCheck& b, const std::vector<geometry::Pose3>& poses,
                         const std::vector<TrackPosition>& track, const LoopConsistencyOptions& options);
CycleCheck checkLoopAgainstOdometry(const LoopToCheck& loop, const std::vector<geometry::Pose3>& poses,
                                    const std::vector<TrackPosition>& track, const LoopConsistencyOptions& options);

struct LoopVerdict {
  bool consistent = false;
  std::size_t partners = 0;  // other loops it agrees with in the kept set
  // "consistent", "odometry" (the only loop, agrees with it), "odometry-disagrees" (the only
  // loop and off the odometry, or any loop beyond the plausibility bound),
  // "inconsistent" (outside the largest consistent set), "no-partner" (no two loops agree).
  std::string kind;
  std::string reason;  // why it is kept or not, for the operator
};

// One verdict per loop. Throws std::invalid_argument for bad options or indices.
std::vector<LoopVerdict> verifyLoopConsistency(const std::vector<LoopToCheck>& loops,
                                               const std::vector<geometry::Pose3>& poses,
                                               const std::vector<TrackPosition>& track,
                                               const LoopConsistencyOptions& options);

}  // namespace mapstation::registration
