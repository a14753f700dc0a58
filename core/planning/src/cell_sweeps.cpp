#include "mapstation/planning/cell_sweeps.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

#include "mapstation/planning/corner_rounding.hpp"
#include "mapstation/planning/ramped_uturn.hpp"

namespace mapstation::planning {
namespace {

// A rounded U-turn from the end of one lane to the start of the next, driven at the speed its
// curvature allows instead of two full stops: a half circle over the lane gap beyond the farther
// lane end (the nearer lane extended to it). Its chords turn by less than the checker's 5°, so the time
// model (and the checker) drive it as a curve. `prev_start` is where the lane ending at `end`
// began, `next_end` where the next lane goes. Returns false (nothing changed) when the lanes are
// not neighbours, too short for the cut or the half circle is not free.
bool roundedUTurn(std::vector<Eigen::Vector2d>& path, const Eigen::Vector2d& prev_start, const Eigen::Vector2d& start,
                  const Eigen::Vector2d& next_end, double spacing, const GridPaths& paths) {
  const Eigen::Vector2d end = path.back();
  const Eigen::Vector2d lane = end - prev_start;
  const double lane_len = lane.norm();
  if (lane_len < 1e-6) return false;
  const Eigen::Vector2d d = lane / lane_len;
  const Eigen::Vector2d next = next_end - start;
  const double next_len = next.norm();
  if (next_len < 1e-6 || next.dot(d) / next_len > -0.999) return false;  // not antiparallel
  const Eigen::Vector2d gap = start - end;
  const double along = gap.dot(d);
  const Eigen::Vector2d lateral = gap - along * d;
  const double w = lateral.norm();
  // Neighbouring lanes whose ends nearly line up; a longer extension drives over covered ground.
  if (w < 0.5 * spacing || w > 1.5 * spacing || std::abs(along) > 0.5 * spacing) return false;
  const double radius = 0.5 * w;
  // The common end line, in the along coordinate of the first lane (its end at 0): the farther of
  // the two ends, so both lanes are driven in full (the shorter one extended) and the half circle
  // lies beyond them, where the free space allows; cut back into the lanes it would leave pockets
  // for the fill-in, which costs more than the stops it saves.
  const double cut = std::max(0.0, along);
  if ((along - cut) >= next_len - 1e-3) return false;
  const Eigen::Vector2d a = end + cut * d;
  const Eigen::Vector2d b = start + (cut - along) * d;
  if (!paths.lineOfSight(end, a) || !paths.lineOfSight(start, b)) return false;
  const Eigen::Vector2d centre = 0.5 * (a + b), u = (a - centre) / radius;
  constexpr int kSteps = 45;  // 4° per chord: below 5° even after the CSV's rounding to 0.1 mm
  std::vector<Eigen::Vector2d> arc;
  arc.reserve(kSteps + 1);
  for (int k = 0; k <= kSteps; ++k) {
    const double t = M_PI * k / kSteps;
    arc.push_back(centre + radius * (std::cos(t) * u + std::sin(t) * d));
  }
  arc.back() = b;
  for (int k = 1; k <= kSteps; ++k) {
    if (!paths.lineOfSight(arc[k - 1], arc[k])) return false;
  }
  if ((a - end).norm() > 1e-9) path.push_back(a);
  path.insert(path.end(), arc.begin() + 1, arc.end());
  return true;
}

}  // namespace

std::vector<Sweep> sweepVariants(int cell, const CellLanes& lanes, GridPaths& paths, const KinematicLimits& limits,
                                 double spacing, std::size_t max_link_expansions, RampedUTurns* turns,
                                 double give_up_above_s, bool* gave_up) {
  if (gave_up) *gave_up = false;
  std::vector<Sweep> out;
  if (lanes.lanes.empty()) return out;
  const int n = static_cast<int>(lanes.lanes.size());
  // The four variants drive the same links between runs, two of them backwards: each grid search
  // is made once (they were most of the sweep generation's time on cluttered maps).
  std::vector<std::pair<Segment, std::optional<std::vector<Eigen::Vector2d>>>> links;
  const auto connect = [&](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    for (const auto& [ends, path] : links) {
      if (ends.first == a && ends.second == b) return path;
      if (ends.first == b && ends.second == a) {
        if (!path) return path;
        return std::optional<std::vector<Eigen::Vector2d>>(std::vector<Eigen::Vector2d>(path->rbegin(), path->rend()));
      }
    }
    links.push_back({{a, b}, paths.connect(a, b, max_link_expansions)});
    return links.back().second;
  };
  std::optional<RampedUTurns> own;
  RampedUTurns& ramped = turns ? *turns : own.emplace(limits);
  // Two of the four variants are the other two driven backwards: with an even number of lanes
  // 1 is 0 reversed and 3 is 2 reversed, with an odd number 3 is 0 and 2 is 1. A reversed path
  // takes the same time (the time model, like the checker's, is the same both ways: braking
  // mirrors accelerating; the copy keeps its twin's figure, equal to the reversed path's up to
  // rounding) and covers the same cells, and its turns and links are the same curves, so those
  // two are not built again (half of the sweep generation).
  const auto reverseOf = [n](int variant) {
    if (n % 2 == 0) return variant == 1 ? 0 : variant == 3 ? 2 : -1;
    return variant == 3 ? 0 : variant == 2 ? 1 : -1;
  };
  std::vector<int> built(4, -1);  // variant -> index in `out`
  bool given_up = false;  // the first variant built is slower than give_up_above_s
  for (int variant = 0; variant < 4; ++variant) {
    const int twin = reverseOf(variant);
    if (given_up && twin < 0) {
      if (gave_up) *gave_up = true;  // a variant with other links left out
      continue;
    }
    if (twin >= 0) {
      if (built[twin] < 0) continue;  // its twin has no path either
      Sweep s = out[built[twin]];
      s.variant = variant;
      std::reverse(s.path.begin(), s.path.end());
      built[variant] = static_cast<int>(out.size());
      out.push_back(std::move(s));
      continue;
    }
    const bool reverse_order = variant & 1;
    const bool first_backwards = variant & 2;
    Sweep s;
    s.cell = cell;
    s.angle = lanes.angle;
    s.variant = variant;
    s.lanes = n;
    bool ok = true;
    Eigen::Vector2d run_start = Eigen::Vector2d::Zero();
    for (int i = 0; i < n && ok; ++i) {
      const auto& runs = lanes.lanes[reverse_order ? n - 1 - i : i];
      const bool backwards = ((i % 2) == 1) != first_backwards;
      for (int r = 0; r < static_cast<int>(runs.size()); ++r) {
        const Segment& seg = runs[backwards ? runs.size() - 1 - r : r];
        const Eigen::Vector2d from = backwards ? seg.second : seg.first;
        const Eigen::Vector2d to = backwards ? seg.first : seg.second;
        if (s.path.empty()) {
          s.path.push_back(from);
        } else if (!(spacing > 0.0 && (appendRampedUTurn(s.path, run_start, from, to, spacing, paths, ramped) ||
                                       roundedUTurn(s.path, run_start, from, to, spacing, paths)))) {
          const auto link = connect(s.path.back(), from);
          if (!link) { ok = false; break; }
          s.path.insert(s.path.end(), link->begin() + 1, link->end());
        }
        run_start = s.path.back();
        s.path.push_back(to);
      }
    }
    if (!ok) continue;
    // The detours around small obstacles and the links at ragged lane ends, as curves where the
    // free space allows (with the rounded U-turns: the cost the tour search sees is the real one).
    // Each corner is judged on a window of the path; the whole sweep keeps the rounding only
    // when the time model drives it faster.
    // pathTime: the same total as timePath without its per-vertex vectors (every variant is timed
    // twice).
    double time = pathTime(s.path, limits);
    if (spacing > 0.0) {
      std::vector<Eigen::Vector2d> round = s.path;
      if (roundCorners(round, nullptr, paths, limits).rounded > 0) {
        const double round_time = pathTime(round, limits);
        if (round_time < time) {
          s.path = std::move(round);
          time = round_time;
        }
      }
    }
    s.time = time;
    s.length = 0.0;
    for (std::size_t i = 1; i < s.path.size(); ++i) s.length += (s.path[i] - s.path[i - 1]).norm();
    built[variant] = static_cast<int>(out.size());
    given_up = out.empty() && time > give_up_above_s;
    out.push_back(std::move(s));
  }
  return out;
}

}  // namespace mapstation::planning
