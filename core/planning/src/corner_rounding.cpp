#include "mapstation/planning/corner_rounding.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mapstation::planning {
namespace {

using Vec = Eigen::Vector2d;

double cross(const Vec& a, const Vec& b) { return a.x() * b.y() - a.y() * b.x(); }

// Signed turn from direction a to direction b (rad, left positive).
double signedTurn(const Vec& a, const Vec& b) { return std::atan2(cross(a, b), a.dot(b)); }

// The most vertices one arc replaces (CornerRoundingOptions::max_merged_vertices is capped here).
constexpr int kMaxRun = 16;

struct Arc {
  std::vector<Vec> points;  // tangent point in, chord vertices, tangent point out
  double radius = 0.0;
};

}  // namespace

CornerRoundingResult roundCorners(std::vector<Vec>& path, std::vector<std::uint8_t>* flags, const GridPaths& paths,
                                  const KinematicLimits& limits, const CornerRoundingOptions& o, std::size_t first,
                                  std::size_t last) {
  CornerRoundingResult result;
  const std::size_t n = path.size();
  result.new_index.resize(n);
  for (std::size_t i = 0; i < n; ++i) result.new_index[i] = i;
  if (n < 3) return result;
  if (last == 0 || last > n) last = n;
  const bool with_flags = flags && flags->size() == n;
  const double sharp = limits.sharp_turn_deg * M_PI / 180.0;
  const double tan_sharp = sharp < M_PI / 2.0 ? std::tan(sharp) : std::numeric_limits<double>::infinity();
  const double chord_turn = std::min(o.max_chord_turn_deg, 0.9 * limits.sharp_turn_deg) * M_PI / 180.0;
  // Beyond this radius the curve is driven at v_max: a larger one only cuts more of the corner.
  const double r_full_speed = limits.v_max * limits.v_max / limits.a_max;

  // The path without zero-length segments (kept: the index of each vertex's surviving copy).
  std::vector<Vec> p;
  std::vector<std::size_t> orig;  // p index -> first input index
  std::vector<std::size_t> to_p(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (p.empty() || (path[i] - p.back()).norm() > 1e-9) p.push_back(path[i]), orig.push_back(i);
    to_p[i] = p.size() - 1;
  }
  const std::size_t m = p.size();
  if (m < 3) return result;

  std::vector<Vec> out;
  std::vector<std::uint8_t> out_flags;
  std::vector<std::size_t> p_new(m);
  out.reserve(m + m / 2);
  out.push_back(p[0]);
  if (with_flags) out_flags.push_back((*flags)[orig[0]]);
  p_new[0] = 0;
  const auto turnAt = [&](std::size_t k) { return signedTurn(p[k] - p[k - 1], p[k + 1] - p[k]); };

  // The time of a local window: the last two vertices out, `middle`, then p[from..to]; driven
  // rest to rest at its ends, which both variants of a corner share.
  std::vector<Vec> window;
  const auto windowTime = [&](const std::vector<Vec>& middle, std::size_t from, std::size_t to) {
    window.clear();
    if (out.size() >= 2) window.push_back(out[out.size() - 2]);
    window.push_back(out.back());
    for (const Vec& v : middle) {
      if ((v - window.back()).norm() > 1e-9) window.push_back(v);
    }
    for (std::size_t q = from; q <= to; ++q) window.push_back(p[q]);
    return pathTime(window, limits);
  };

  std::size_t k = 1;
  std::vector<Vec> best_arc, arc, corner_pts;
  while (k + 1 < m) {
    const bool in_range = orig[k] >= first && orig[k] < last;
    // Most vertices (the chords of curves, straight lane pieces) turn clearly less than the sharp
    // angle: told so without the arctangent (a relative margin far beyond its rounding), which
    // decides only the vertices near or above it, as before.
    const Vec in = p[k] - p[k - 1], out_dir = p[k + 1] - p[k];
    const double dot = in.dot(out_dir);
    const bool surely_gentle = dot > 0.0 && std::abs(cross(in, out_dir)) < dot * tan_sharp * (1.0 - 1e-6);
    const double turn0 = in_range && !surely_gentle ? turnAt(k) : 0.0;
    bool done = false;
    if (in_range && std::abs(turn0) > sharp) {
      const int max_j = std::min<int>({o.max_merged_vertices - 1, static_cast<int>(m) - 2 - static_cast<int>(k), kMaxRun - 1});
      const std::size_t wend = std::min(m - 1, k + static_cast<std::size_t>(max_j) + 2);
      // The corner as it is: the baseline an arc has to beat (a small arc between close lanes
      // is slower than two stops and the short link between them).
      corner_pts.clear();
      double best_time = windowTime(corner_pts, k, wend) - 1e-6;
      std::size_t best_e = 0;
      best_arc.clear();
      // The turns of vertices k..k + max_j summed in order (each run's total below is its
      // prefix, the same sum), and whether each prefix turns one way: one arctangent per vertex,
      // not one per vertex and run.
      double run_total[kMaxRun];
      bool run_same_way[kMaxRun];
      {
        double total = 0.0;
        bool same_way = true;
        for (int j = 0; j <= max_j; ++j) {
          const double tq = j == 0 ? turn0 : turnAt(k + static_cast<std::size_t>(j));
          same_way &= (tq > 0) == (turn0 > 0) || std::abs(tq) < 1e-9;
          total += tq;
          run_total[j] = total, run_same_way[j] = same_way;
        }
      }
      // Runs of vertices k..k+j turning the same way whose total turn one arc can take.
      for (int j = max_j; j >= 0; --j) {
        const std::size_t e = k + static_cast<std::size_t>(j);  // last replaced vertex
        if (orig[e] >= last) continue;
        const double total = run_total[j];
        const bool same_way = run_same_way[j];
        const double theta = std::abs(total);
        if (!same_way || theta <= sharp || theta > M_PI * 175.0 / 180.0) continue;
        const Vec& a_start = out.back();  // the incoming segment starts here (the previous arc's end)
        const Vec din = (p[k] - p[k - 1]).normalized(), dout = (p[e + 1] - p[e]).normalized();
        const double in_len = (p[k] - a_start).norm(), in_full = (p[k] - p[k - 1]).norm();
        const double out_len = (p[e + 1] - p[e]).norm();
        // The corner C where the line in meets the line out: C = p[k] + c1 din = p[e] - c2 dout.
        const double denom = cross(din, dout);
        if (std::abs(denom) < 1e-9) continue;
        const Vec w = p[e] - p[k];
        const double c1 = cross(w, dout) / denom, c2 = -cross(w, din) / denom;
        const Vec corner = p[k] + c1 * din;
        // Tangent length t: in point p[k] + (c1 - t) din within the last half of the segment in (or
        // what the previous arc left of it), out point p[e] + (t - c2) dout within the first half
        // of the segment out (the whole of it when it ends the path).
        const double in_avail = std::min(in_len, (k == 1 ? 1.0 : 0.5) * in_full);
        const double out_avail = (e + 2 == m ? 1.0 : 0.5) * out_len;
        const double t_lo = std::max({c1, c2, 0.0}), t_hi = std::min(c1 + in_avail, c2 + out_avail);
        if (t_hi <= t_lo) continue;
        const double tan_half = std::tan(theta / 2.0);
        const int chords = std::max(1, static_cast<int>(std::ceil(theta / chord_turn)));
        const double step = theta / chords;
        const double r_min = o.min_chord_m / (2.0 * std::sin(step / 2.0));
        const double r_lo = std::max(r_min, t_lo / tan_half);
        const double sign = total > 0 ? 1.0 : -1.0;
        for (double r = std::min(t_hi / tan_half, r_full_speed); r >= r_lo; r *= 0.75) {
          const double t = r * tan_half;
          const Vec t_in = corner - t * din, t_out = corner + t * dout;
          const Vec nrm = sign * Vec(-din.y(), din.x());  // towards the centre
          const Vec centre = t_in + r * nrm;
          // The arc must pass near every vertex it replaces (their coverage discs).
          bool near = true;
          for (std::size_t q = k; q <= e && near; ++q) near = std::abs((p[q] - centre).norm() - r) <= o.max_deviation_m;
          if (!near) continue;
          arc.clear();
          const Vec u = t_in - centre;
          for (int c = 0; c <= chords; ++c) {
            const double phi = sign * step * c;
            arc.push_back(centre + Vec(std::cos(phi) * u.x() - std::sin(phi) * u.y(),
                                       std::sin(phi) * u.x() + std::cos(phi) * u.y()));
          }
          arc.back() = t_out;
          bool free = paths.lineOfSight(a_start, t_in);
          for (int c = 1; c <= chords && free; ++c) free = paths.lineOfSight(arc[c - 1], arc[c]);
          if (!free) continue;
          const double time = windowTime(arc, e + 1, wend);
          if (time < best_time) best_time = time, best_arc = arc, best_e = e;
          break;  // the largest free radius of this run: smaller ones are slower
        }
      }
      if (!best_arc.empty()) {
        const std::uint8_t flag = with_flags ? (*flags)[orig[k]] : 0;
        for (std::size_t q = k; q <= best_e; ++q) p_new[q] = out.size();
        for (const Vec& v : best_arc) {
          if ((v - out.back()).norm() > 1e-9) {
            out.push_back(v);
            if (with_flags) out_flags.push_back(flag);
          }
        }
        ++result.rounded;
        k = best_e + 1;
        done = true;
      }
    }
    if (!done) {
      p_new[k] = out.size();
      out.push_back(p[k]);
      if (with_flags) out_flags.push_back((*flags)[orig[k]]);
      ++k;
    }
  }
  p_new[m - 1] = out.size();
  out.push_back(p[m - 1]);
  if (with_flags) out_flags.push_back((*flags)[orig[m - 1]]);
  for (std::size_t i = 0; i < n; ++i) result.new_index[i] = p_new[to_p[i]];
  path = std::move(out);
  if (with_flags) *flags = std::move(out_flags);
  return result;
}

}  // namespace mapstation::planning
