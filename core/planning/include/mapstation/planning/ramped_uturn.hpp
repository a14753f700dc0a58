#pragma once
// Ramped U-turns between neighbouring lanes. The time model drives a curve at most at
// sqrt(a_max / curvature) and brakes at a_max; a half circle between lanes 0.5 m apart is driven
// at 0.27 m/s and the robot brakes to that speed on the straight lane before it. A curve whose
// radius shrinks while the robot brakes does both at once: with R(s) = R0 - 2 s the speed limit
// sqrt(a_max R) falls exactly as fast as braking at a_max allows (v² = v0² - 2 a_max s), so the
// turn starts at a speed well above the half circle's and brakes inside the curve down to its
// tightest radius at the apex, then mirrors out. On the time model it saves about 1.2 s per turn
// against two rounded quarter circles (measured in a synthetic room with the checker), and it
// fits inside the lanes' own area: its apex sits at the lane ends, so lanes that end at a wall
// turn without any space beyond them.
#include <Eigen/Core>
#include <vector>

#include "mapstation/planning/grid_paths.hpp"
#include "mapstation/planning/time_model.hpp"

namespace mapstation::planning {

struct RampedUTurnOptions {
  double chord_turn_deg = 4.0;  // per chord: below the 5° stop, with room for the CSV's 0.1 mm rounding
  double min_chord_m = 0.012;   // shorter chords would turn too much once rounded to 0.1 mm
  // How far the apex may sit behind the farther of the two lane ends (the lanes cut back): each
  // step back leaves a sliver of the lane ends to the fill-in.
  double max_cut_back_m = 0.1;
};

// The turn's shape in its own frame: entry at (0, 0) heading +y, exit at (gap, 0) heading -y,
// turning towards +x; points in order, the first (0, 0) and the last (gap, 0). Empty when the gap
// is too narrow for the tightest radius the chords allow or too wide for one turn at v_max.
struct RampedUTurnShape {
  std::vector<Eigen::Vector2d> points;
  double depth = 0.0;  // how far the apex lies beyond the entry (m)
};
RampedUTurnShape rampedUTurnShape(double gap, const KinematicLimits& limits, const RampedUTurnOptions& options = {});

// The shapes of the turns of many sweeps, by gap (the lanes of a plan share one spacing): each is
// a bisection over the entry radius, made once.
class RampedUTurns {
 public:
  explicit RampedUTurns(const KinematicLimits& limits, RampedUTurnOptions options = {})
      : limits_(limits), options_(options) {}
  const RampedUTurnShape& shape(double gap);
  const RampedUTurnOptions& options() const { return options_; }

 private:
  KinematicLimits limits_;
  RampedUTurnOptions options_;
  std::vector<std::pair<long, RampedUTurnShape>> shapes_;
};

// Joins the lane that ends at path.back() (and began at `prev_start`, the path's previous vertex)
// to the antiparallel neighbouring lane from `start` to `next_end` by a ramped U-turn whose apex
// lies at the farther lane end (or up to max_cut_back_m behind it, where the free space needs it):
// path.back() moves back along its lane to the turn's entry, the turn's points follow, the last
// of them on the next lane. Returns false (path unchanged) when the lanes are not neighbours
// (gap within [0.5, 1.5] spacing), a lane is too short for the turn or no placement is free.
bool appendRampedUTurn(std::vector<Eigen::Vector2d>& path, const Eigen::Vector2d& prev_start,
                       const Eigen::Vector2d& start, const Eigen::Vector2d& next_end, double spacing,
                       const GridPaths& paths, RampedUTurns& turns);

}  // namespace mapstation::planning
