#include "mapstation/planning/ramped_uturn.hpp"

#include <algorithm>
#include <cmath>

namespace mapstation::planning {
namespace {

using Vec = Eigen::Vector2d;

// The first half of the turn (entry to apex, heading +y to +x) for an entry radius r0: chords
// turning by at most `step`, the radius R(s) = max(r_min, r0 - 2 s) along the arc length s.
// `visit(p)` gets each chord's end; returns the apex.
template <class Visit>
Vec walkHalfTurn(double r0, double r_min, double step, double min_chord, Visit visit) {
  double heading = 0.0, s = 0.0;
  Vec p = Vec::Zero();
  while (heading < M_PI / 2.0 - 1e-9) {
    const double radius = std::max(r_min, r0 - 2.0 * s);
    double turn = std::min(step, M_PI / 2.0 - heading);
    const double chord = std::max(min_chord, radius * turn);
    turn = std::min(turn, chord / radius);
    const double h = heading + turn / 2.0;  // a chord of a circle has the mean heading of its ends
    p += chord * Vec(std::sin(h), std::cos(h));
    visit(p);
    heading += turn;
    s += chord;
  }
  return p;
}

std::vector<Vec> halfTurn(double r0, double r_min, double step, double min_chord) {
  std::vector<Vec> pts{Vec::Zero()};
  walkHalfTurn(r0, r_min, step, min_chord, [&pts](const Vec& p) { pts.push_back(p); });
  return pts;
}

}  // namespace

RampedUTurnShape rampedUTurnShape(double gap, const KinematicLimits& limits, const RampedUTurnOptions& o) {
  RampedUTurnShape out;
  const double step = std::min(o.chord_turn_deg, 0.9 * limits.sharp_turn_deg) * M_PI / 180.0;
  if (!(gap > 0.0) || !(step > 0.0)) return out;
  // The tightest radius whose chords at `step` are still min_chord long (5 % margin).
  const double r_min = 1.05 * o.min_chord_m / (2.0 * std::sin(step / 2.0));
  // Beyond this entry radius the speed limit is above v_max: the turn would be driven at v_max.
  const double r_max = limits.v_max * limits.v_max / limits.a_max;
  // The width alone (the bisection's 40 steps need no points).
  const auto width = [&](double r0) { return 2.0 * walkHalfTurn(r0, r_min, step, o.min_chord_m, [](const Vec&) {}).x(); };
  if (width(r_min) > gap || width(r_max) < gap) return out;
  double lo = r_min, hi = r_max;
  for (int i = 0; i < 40; ++i) {
    const double mid = 0.5 * (lo + hi);
    (width(mid) > gap ? hi : lo) = mid;
  }
  std::vector<Vec> half = halfTurn(lo, r_min, step, o.min_chord_m);
  half.back().x() = 0.5 * gap;  // within 1e-9 m of it after the bisection
  out.depth = half.back().y();
  out.points = half;
  for (std::size_t k = half.size() - 1; k-- > 0;) out.points.emplace_back(gap - half[k].x(), half[k].y());
  out.points.back() = Vec(gap, 0.0);
  return out;
}

const RampedUTurnShape& RampedUTurns::shape(double gap) {
  const long key = std::lround(gap * 1e4);  // 0.1 mm: the lanes of a cell share one gap
  for (const auto& [k, s] : shapes_)
    if (k == key) return s;
  shapes_.emplace_back(key, rampedUTurnShape(static_cast<double>(key) * 1e-4, limits_, options_));
  return shapes_.back().second;
}

bool appendRampedUTurn(std::vector<Vec>& path, const Vec& prev_start, const Vec& start, const Vec& next_end,
                       double spacing, const GridPaths& paths, RampedUTurns& turns) {
  if (path.empty()) return false;
  const Vec end = path.back();
  const Vec lane = end - prev_start;
  const double lane_len = lane.norm();
  if (lane_len < 1e-6) return false;
  const Vec d = lane / lane_len;
  const Vec next = next_end - start;
  const double next_len = next.norm();
  if (next_len < 1e-6 || next.dot(d) / next_len > -0.999) return false;  // not antiparallel
  const Vec gap = start - end;
  const double along = gap.dot(d);
  const Vec lateral = gap - along * d;
  const double w = lateral.norm();
  if (w < 0.5 * spacing || w > 1.5 * spacing || std::abs(along) > 0.5 * spacing) return false;
  const RampedUTurnShape& shape = turns.shape(w);
  if (shape.points.empty()) return false;
  const Vec side = lateral / w;
  std::vector<Vec> pts(shape.points.size());
  // The apex at the farther lane end (both lanes driven up to it), else a little behind it.
  const double farther = std::max(0.0, along);
  for (double cut = 0.0; cut <= turns.options().max_cut_back_m + 1e-9; cut += 0.025) {
    const double entry_along = farther - cut - shape.depth;  // along the first lane, from its end
    if (entry_along <= -lane_len + 1e-3) return false;             // the lanes are too short for it
    if (along - entry_along >= next_len - 1e-3) return false;      // (the next lane runs from `along` back)
    const Vec entry = end + entry_along * d;
    for (std::size_t k = 0; k < pts.size(); ++k) pts[k] = entry + shape.points[k].x() * side + shape.points[k].y() * d;
    pts.back() = start + (entry_along - along) * d;  // on the next lane's line
    bool free = entry_along <= 0.0 || paths.lineOfSight(end, entry);
    free = free && (entry_along <= along || paths.lineOfSight(pts.back(), start));
    for (std::size_t k = 1; k < pts.size() && free; ++k) free = paths.lineOfSight(pts[k - 1], pts[k]);
    if (!free) continue;
    if (entry_along < 0.0) path.back() = entry;
    else if (entry_along > 0.0) path.push_back(entry);
    path.insert(path.end(), pts.begin() + 1, pts.end());
    return true;
  }
  return false;
}

}  // namespace mapstation::planning
